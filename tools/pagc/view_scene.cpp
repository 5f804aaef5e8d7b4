#include "tools/pagc/view_scene.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "base/error.h"
#include "panorama/image_input.h"
#include "panorama/output/npy_writer.h"
#include "panorama/output/png_file.h"
#include "tools/pagc/base64.h"
#include "tools/pagc/cli_common.h"
#include "tools/pagc/exit_codes.h"
#include "tools/pagc/view_image_embed.h"
#include "tools/pagc/view_points.h"
#include "tools/pagc/view_room.h"

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace pagc::cli {
namespace {

nlohmann::json read_json(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CliError(kBadInput, what + " '" + path + "' does not exist or cannot be read");
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw CliError(kBadInput, what + " '" + path + "' is not valid JSON: " + e.what());
  }
}

// j[a][b] as a number; NaN when absent or null (summary.json writes undefined values as null).
double number_at(const nlohmann::json& j, const char* a, const char* b) {
  const auto ia = j.find(a);
  if (ia == j.end() || !ia->is_object()) return NAN;
  const auto ib = ia->find(b);
  return ib != ia->end() && ib->is_number() ? ib->get<double>() : NAN;
}

std::string string_at(const nlohmann::json& j, const char* a, const char* b = nullptr) {
  auto it = j.find(a);
  if (it == j.end()) return "";
  if (b) {
    if (!it->is_object()) return "";
    const auto ib = it->find(b);
    if (ib == it->end()) return "";
    return ib->is_string() ? ib->get<std::string>() : "";
  }
  return it->is_string() ? it->get<std::string>() : "";
}

ojson number_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

// summary.json names the image as infer was given it (relative to infer's working directory):
// try it as given, then beside the results, then its file name beside the results.
std::string find_panorama(const std::string& recorded, const fs::path& dir) {
  if (recorded.empty()) return "";
  std::error_code ec;
  const fs::path p = recorded;
  for (const fs::path& c : {p, dir / p, dir / p.filename()})
    if (fs::is_regular_file(c, ec)) return c.string();
  return "";
}

RgbImage grey_image(int width, int height) {
  RgbImage g;
  g.width = width;
  g.height = height;
  g.rgb.assign(std::size_t(width) * height * 3, 180);
  return g;
}

ojson panel(const char* id, const std::string& title, const std::string& src, const std::string& missing) {
  ojson p;
  p["id"] = id;
  p["title"] = title;
  if (!src.empty())
    p["src"] = src;
  else
    p["missing"] = missing;
  return p;
}

}  // namespace

ViewScene make_view_scene(const std::string& dir_text, const std::string& stem, const ViewSceneOptions& o) {
  const fs::path dir = dir_text;
  const auto file = [&](const char* suffix) { return (dir / (stem + suffix)).string(); };
  const nlohmann::json summary = read_json(file(".summary.json"), "summary");

  const std::string depth_path = file(".depth.npy");
  output::NpyArrayF32 depth;
  try {
    depth = output::read_npy_f32(depth_path);
  } catch (const Error& e) {
    throw CliError(kBadInput, e.what());
  }
  if (depth.shape.size() != 2 || depth.shape[0] < 1 || depth.shape[1] < 1)
    throw CliError(kBadInput, "depth '" + depth_path + "' is not a 2-D (H, W) array");
  const int H = int(depth.shape[0]), W = int(depth.shape[1]);

  std::vector<std::string> notes;
  if (const auto w = summary.find("warnings"); w != summary.end() && w->is_array())
    for (const auto& s : *w)
      if (s.is_string()) notes.push_back(s.get<std::string>());

  // Panorama: the panel, and the points' colours at the depth grid (as the PLY has them).
  const std::string recorded = string_at(summary, "image", "path");
  const std::string pano_path = find_panorama(recorded, dir);
  std::string problem;
  const std::string pano_src = pano_path.empty() ? "" : image_data_url(pano_path, o.max_image_width, &problem);
  if (pano_path.empty()) problem = "'" + recorded + "' not found";
  RgbImage colors;
  std::string color_source;
  if (!pano_src.empty()) {
    try {
      ImageLoadOptions lo;
      lo.force_resize = true;  // as infer with --force-resize: stretched to the grid
      const RgbImage img = load_panorama(pano_path, lo);
      colors = (img.width == W && img.height == H) ? img : resize_rgb(img, W, H);
      color_source = "panorama";
    } catch (const Error& e) {
      problem = e.what();
    }
  }
  const std::string preview_path = file(".preview.png");
  if (color_source.empty()) {
    const cv::Mat bgr = cv::imread(preview_path, cv::IMREAD_COLOR);
    if (!bgr.empty()) {
      const RgbImage img = output::rgb_from_bgr_mat(bgr);
      colors = (img.width == W && img.height == H) ? img : resize_rgb(img, W, H);
      color_source = "depth preview";
    } else {
      colors = grey_image(W, H);
      color_source = "constant grey";
    }
    notes.push_back("panorama: " + problem + "; the points are coloured by the " + color_source);
  }

  // A --vfov partial panorama written at its own size: the rows span only the band's latitudes
  // (summary.json "valid_band"); at the model's size the grid is the whole 2:1 sphere.
  double rows_vfov_deg = 180.0;
  if (const auto b = summary.find("valid_band"); b != summary.end() && b->is_object() && 2 * H != W) {
    const double band = number_at(summary, "valid_band", "band_vfov_deg");
    if (!(band > 0.0 && band < 180.0))
      throw CliError(kBadInput, "summary '" + file(".summary.json") + "': valid_band.band_vfov_deg is missing or not in (0, 180)");
    rows_vfov_deg = band;
    notes.push_back("partial panorama: the depth rows cover latitudes ±" + format_number(band / 2, 4) + "°");
  }

  ViewScene scene;
  const ViewPoints pts = make_view_points(depth.values, W, H, colors, o.max_points, rows_vfov_deg);
  scene.points = pts.count;
  scene.stride = pts.stride;

  // Layout: the room mesh needs the decoded layout and both heights.
  const std::string layout_path = file(".layout.json");
  std::error_code ec;
  const bool layout_file = fs::is_regular_file(layout_path, ec);
  const auto lg = summary.find("layout");
  const bool layout_decoder = layout_file || (lg != summary.end() && lg->is_object() && lg->contains("valid"));
  const double h_c = number_at(summary, "camera_height_m", "value");
  const double h_u = number_at(summary, "ceiling_distance_m", "value");
  ViewRoomResult room;
  if (!layout_decoder)
    room.missing = "the model has no layout decoder";
  else if (!layout_file)
    room.missing = "'" + layout_path + "' is missing";
  else
    room = make_view_room(read_json(layout_path, "layout"), h_c, h_u);

  ojson& j = scene.json;
  j["format"] = "pagc-view/1";
  j["stem"] = stem;
  j["image"] = {{"path", recorded}, {"found", !pano_src.empty()}};
  std::string preview_problem, overlay_problem;
  const std::string preview_src = image_data_url(preview_path, o.max_image_width, &preview_problem);
  std::string overlay_src;
  if (layout_decoder) overlay_src = image_data_url(file(".layout.png"), o.max_image_width, &overlay_problem);
  j["panels"] = ojson::array(
      {panel("panorama", "panorama", pano_src, problem),
       panel("depth", "depth D_f (" + stem + ".preview.png)", preview_src, preview_problem),
       panel("layout", "layout overlay: ceiling and floor boundaries, corners (" + stem + ".layout.png)", overlay_src,
             layout_decoder ? overlay_problem : "the model has no layout decoder")});
  ojson p;
  p["count"] = pts.count;
  p["stride"] = pts.stride;
  p["grid"] = {W, H};
  p["positions"] = base64_encode(pts.positions.data(), pts.positions.size() * sizeof(float));
  p["colors"] = base64_encode(pts.colors);
  p["color_source"] = color_source;
  j["points"] = p;
  j["layout_decoder"] = layout_decoder;
  if (room.room) {
    ojson plan = ojson::array();
    for (const auto& [x, z] : room.room->floor_plan_m) plan.push_back({x, z});
    j["room"] = {{"floor_plan_m", plan}, {"floor_y_m", room.room->floor_y_m}, {"ceiling_y_m", room.room->ceiling_y_m}};
    scene.room_walls = int(room.room->floor_plan_m.size());
  } else {
    j["room"] = nullptr;
    scene.room_missing = room.missing;
  }
  j["room_missing"] = room.missing;
  ojson s;
  s["model"] = string_at(summary, "model", "variant");
  s["device"] = string_at(summary, "device");
  s["camera_height_m"] = number_or_null(h_c);
  s["camera_height_source"] = string_at(summary, "camera_height_m", "source");
  s["ceiling_distance_m"] = number_or_null(h_u);
  s["ceiling_source"] = string_at(summary, "ceiling_distance_m", "source");
  if (lg != summary.end() && lg->is_object()) {
    s["layout_valid"] = lg->value("valid", false);
    s["layout_corners"] = lg->value("corners", 0);
  }
  j["summary"] = s;
  j["notes"] = notes;
  return scene;
}

}  // namespace pagc::cli
