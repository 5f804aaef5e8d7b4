#include "synth/sample_files.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include <opencv2/core.hpp>

#include "base/error.h"
#include "panorama/geometry/height_ratio.h"
#include "base/atomic_file.h"
#include "panorama/output/corner_text.h"
#include "panorama/output/depth_png.h"
#include "panorama/output/layout_json.h"
#include "panorama/output/npy_writer.h"
#include "panorama/output/png_file.h"
#include "synth/scene_dressing_json.h"

namespace pagc::synth {
namespace {

using ojson = nlohmann::ordered_json;

ojson vec(const Eigen::Vector3d& v) { return ojson::array({v.x(), v.y(), v.z()}); }
ojson vec(const Eigen::Vector2d& v) { return ojson::array({v.x(), v.y()}); }

ojson plan_json(const geometry::FloorPlan& p) {
  ojson a = ojson::array();
  for (const auto& v : p) a.push_back(vec(v));
  return a;
}

ojson box_json(const AxisBox& b) { return {{"lo", vec(b.lo)}, {"hi", vec(b.hi)}}; }

void write_mask(const std::string& path, const std::vector<uint8_t>& v, int w, int h, uint8_t scale) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) row[x] = static_cast<uint8_t>(v[static_cast<size_t>(y) * w + x] * scale);
  }
  output::write_png(path, m);
}

void write_json(const std::string& path, const ojson& j) { write_file_atomic(path, j.dump(1) + "\n"); }

}  // namespace

ojson synth_layout_json(const SynthSample& s) {
  const int h = s.image.height;
  const double h_c = s.scene.camera_height, h_u = s.scene.ceiling_distance();
  output::LayoutColumns cols;
  cols.height = h;
  cols.phi_ceil.assign(s.gt.columns.phi_ceil.begin(), s.gt.columns.phi_ceil.end());
  cols.phi_floor.assign(s.gt.columns.phi_floor.begin(), s.gt.columns.phi_floor.end());
  ojson j = output::make_layout_json(cols);
  // HorizonNet's inference fields: ceiling at z0 = 50 above the camera, floor at z1 = −z0·h_c/h_u.
  const double z0 = geometry::kHorizonNetZ0, z1 = -z0 * h_c / h_u;
  const nlohmann::json uv = geometry::to_uv_json(s.gt.corners, z0, z1);
  j["z0"] = z0;
  j["z1"] = z1;
  j["uv"] = ojson::parse(uv.at("uv").dump());
  ojson corners = ojson::array();
  for (const auto& c : s.gt.corners.corners) corners.push_back({c.x, c.y_ceil, c.y_floor});
  j["corners"] = corners;
  j["camera_height_m"] = h_c;
  j["ceiling_distance_m"] = h_u;
  j["room_height_m"] = s.scene.room_height;
  j["kappa"] = h_u / h_c;
  j["floor_plan_m"] = plan_json(s.scene.plan);
  return j;
}

ojson synth_meta_json(const SynthSample& s) {
  const SynthScene& sc = s.scene;
  ojson j;
  j["format"] = "pagc-synth-meta/1";
  j["generator"] = generator_version(sc.style);
  j["seed"] = sc.seed;
  j["width"] = s.image.width;
  j["height"] = s.image.height;
  j["rgb_samples"] = s.render.rgb_samples;
  j["room_type"] = to_string(sc.shape);
  j["corners"] = static_cast<int>(sc.plan.size());
  j["camera_height_m"] = sc.camera_height;
  j["ceiling_height_m"] = sc.room_height;
  j["ceiling_distance_m"] = sc.ceiling_distance();
  j["camera_position_m"] = ojson::array({sc.camera.x(), sc.camera_height, sc.camera.y()});
  j["frames"] =
      "world: X, Z floor plan (room's bounding box from the origin), height above the floor; camera: "
      "docs/spec/GEOMETRY.md 1.2 (x right, y down, z forward), x_c = X - camera.X, z_c = Z - camera.Z, "
      "y_c = camera height - height";
  j["floor_plan_world_m"] = plan_json(sc.plan_world);
  j["floor_plan_camera_m"] = plan_json(sc.plan);
  ojson openings = ojson::array();
  for (const auto& o : sc.openings)
    openings.push_back({{"kind", to_string(o.kind)},
                        {"edge", o.edge},
                        {"along_m", {o.s0, o.s1}},
                        {"y_top", o.y_top},
                        {"y_bottom", o.y_bottom},
                        {"volume", box_json(o.volume)}});
  j["openings"] = openings;
  ojson structures = ojson::array();
  for (const auto& st : sc.structures) structures.push_back({{"kind", to_string(st.kind)}, {"box", box_json(st.box)}});
  j["structures"] = structures;
  ojson furniture = ojson::array();
  for (const auto& f : sc.furniture) furniture.push_back({{"kind", to_string(f.kind)}, {"box", box_json(f.box)}});
  j["furniture"] = furniture;
  if (sc.style == SynthStyle::Realistic) j["realistic"] = scene_dressing_json(sc);
  const Materials& m = sc.materials;
  j["materials"] = {{"floor", to_string(m.floor_style)},
                    {"floor_albedo", vec(m.floor_albedo)},
                    {"wall_albedo", vec(m.wall_albedo)},
                    {"wall_stripes", m.wall_stripes},
                    {"ceiling_albedo", vec(m.ceiling_albedo)},
                    {"baseboard_height_m", m.baseboard_height}};
  j["light"] = {{"to_light", vec(sc.light.to_light)},
                {"ambient", sc.light.ambient},
                {"diffuse", sc.light.diffuse},
                {"fill", sc.light.fill},
                {"exposure", sc.light.exposure}};
  j["irregular_rule"] = {{"tau", s.gt.irregular_rule.tau},
                         {"mode", s.gt.irregular_rule.mode == geometry::IrregularThreshold::Absolute ? "absolute"
                                                                                                      : "relative"}};
  // No "camera" key under CameraMode::None, so that meta.json keeps the bytes it had before the
  // camera existed.
  if (s.camera_options.mode == CameraMode::Phone) j["camera"] = camera_json(s.camera, s.camera_applied);
  size_t bg = 0, ir = 0;
  for (size_t i = 0; i < s.image.depth.size(); ++i) {
    bg += s.image.background[i];
    ir += s.gt.irregular[i];
  }
  const double n = static_cast<double>(s.image.depth.size());
  const auto [dmin, dmax] = std::minmax_element(s.image.depth.begin(), s.image.depth.end());
  j["stats"] = {{"background_fraction", bg / n},
                {"irregular_fraction", ir / n},
                {"depth_min_m", *dmin},
                {"depth_max_m", *dmax}};
  return j;
}

void write_synth_sample(const std::string& dir, const SynthSample& s) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::BadFile, "cannot create sample directory '" + dir + "': " + ec.message());
  const int w = s.image.width, h = s.image.height;
  const std::string d = dir + "/";
  output::write_png(d + "rgb.png", output::bgr_mat_from_rgb(s.image.rgb, "synthetic RGB", d + "rgb.png"));
  const std::vector<float> depth(s.image.depth.begin(), s.image.depth.end());
  output::write_depth_png(d + "depth.png", depth, w, h);
  output::write_npy_f32(d + "depth.npy", depth, w, h);
  write_mask(d + "background.png", s.image.background, w, h, 255);
  write_mask(d + "irregular.png", s.gt.irregular, w, h, 255);
  std::vector<uint8_t> labels(s.image.label.size());
  for (size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<uint8_t>(s.image.label[i]);
  write_mask(d + "labels.png", labels, w, h, 1);
  output::write_cor_txt(d + "layout.txt", s.gt.corners);
  write_json(d + "layout.json", synth_layout_json(s));
  write_json(d + "meta.json", synth_meta_json(s));
}

}  // namespace pagc::synth
