#include "tools/pagc/eval_list.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "panorama/geometry/dataset_layouts.h"
#include "panorama/output/npy_writer.h"
#include "tools/pagc/exit_codes.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

std::optional<double> parse_number(const std::string& s) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::string resolve(const std::string& root, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? p : (fs::path(root) / path).lexically_normal().string();
}

}  // namespace

std::vector<EvalEntry> read_eval_list(const std::string& list_path, const std::string& root_in) {
  std::ifstream f(list_path);
  if (!f) throw CliError(kBadInput, "list '" + list_path + "' cannot be read");
  const std::string root = !root_in.empty() ? root_in
                           : fs::path(list_path).parent_path().empty() ? std::string(".")
                                                                        : fs::path(list_path).parent_path().string();
  std::vector<EvalEntry> out;
  std::string text;
  int line_no = 0;
  while (std::getline(f, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::istringstream ss(text);
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string where = list_path + ":" + std::to_string(line_no) + ": ";
    if (tok.size() < 2) throw CliError(kBadInput, where + "expected 'image depth [depth_scale] [layout]'");
    EvalEntry e;
    e.line = line_no;
    e.image = resolve(root, tok[0]);
    if (tok[1] != "-") e.depth = resolve(root, tok[1]);
    for (size_t i = 2; i < tok.size(); ++i) {
      const std::string& t = tok[i];
      if (t.rfind("camera_height=", 0) == 0) {
        const auto v = parse_number(t.substr(14));
        if (!v || !(*v > 0) || !std::isfinite(*v))
          throw CliError(kBadInput, where + "'" + t + "': the camera height must be a positive number of metres");
        e.camera_height = *v;
      } else if (t.rfind("layout_prediction=", 0) == 0) {
        if (t.size() == 18) throw CliError(kBadInput, where + "'layout_prediction=' names no file");
        if (!e.layout_prediction.empty()) throw CliError(kBadInput, where + "two layout predictions ('" + t + "')");
        e.layout_prediction = resolve(root, t.substr(18));
      } else if (const auto v = parse_number(t)) {
        if (e.depth_scale) throw CliError(kBadInput, where + "two depth scales ('" + t + "')");
        if (!(*v > 0) || !std::isfinite(*v))
          throw CliError(kBadInput, where + "depth scale '" + t + "' must be a positive number (units per metre)");
        e.depth_scale = *v;
      } else {
        if (!e.layout.empty()) throw CliError(kBadInput, where + "two layout files ('" + t + "')");
        e.layout = resolve(root, t);
      }
    }
    if (!e.layout_prediction.empty() && e.layout.empty())
      throw CliError(kBadInput, where + "a layout_prediction needs a GT layout to be scored against");
    out.push_back(std::move(e));
  }
  if (out.empty()) throw CliError(kBadInput, "list '" + list_path + "' has no entries");
  return out;
}

std::vector<float> read_gt_depth(const EvalEntry& e, double default_png_scale, int width, int height) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (e.depth.empty()) return std::vector<float>(static_cast<size_t>(width) * height, nan);
  cv::Mat m;  // CV_32F metres
  const std::string ext = fs::path(e.depth).extension().string();
  if (ext == ".npy" || ext == ".NPY") {
    const auto a = output::read_npy_f32(e.depth);
    std::vector<int64_t> s;
    for (int64_t d : a.shape)
      if (d != 1 || s.size() >= 2) s.push_back(d);
    if (s.size() != 2)
      throw Error(ErrorKind::BadFile, "depth '" + e.depth + "': expected a (H, W) array, got " +
                                          std::to_string(a.shape.size()) + " dimensions");
    m = cv::Mat(static_cast<int>(s[0]), static_cast<int>(s[1]), CV_32F);
    const double scale = e.depth_scale.value_or(1.0);
    for (size_t i = 0; i < a.values.size(); ++i) {
      const float v = a.values[i];
      m.ptr<float>()[i] = (std::isfinite(v) && v > 0) ? static_cast<float>(v / scale) : nan;
    }
  } else {
    std::error_code ec;
    if (!fs::is_regular_file(e.depth, ec)) throw Error(ErrorKind::BadFile, "depth '" + e.depth + "' does not exist");
    const cv::Mat raw = cv::imread(e.depth, cv::IMREAD_UNCHANGED);
    if (raw.empty()) throw Error(ErrorKind::BadFile, "depth '" + e.depth + "' is not an image OpenCV can read");
    if (raw.channels() != 1 || (raw.depth() != CV_16U && raw.depth() != CV_8U))
      throw Error(ErrorKind::BadFile, "depth '" + e.depth + "': expected a one-channel 16-bit (or 8-bit) PNG, got " +
                                          std::to_string(raw.channels()) + " channel(s) of " +
                                          (raw.depth() == CV_8U ? "8" : raw.depth() == CV_16U ? "16" : "other") +
                                          "-bit values");
    cv::Mat u16;
    raw.convertTo(u16, CV_32F);
    m = cv::Mat(raw.rows, raw.cols, CV_32F);
    const double scale = e.depth_scale.value_or(default_png_scale);
    for (int y = 0; y < raw.rows; ++y)
      for (int x = 0; x < raw.cols; ++x) {
        const float v = u16.at<float>(y, x);
        m.at<float>(y, x) = v > 0 ? static_cast<float>(v / scale) : nan;
      }
  }
  if (m.rows <= 0 || m.cols <= 0) throw Error(ErrorKind::BadFile, "depth '" + e.depth + "' is empty");
  if (m.cols != width || m.rows != height) {
    cv::Mat r;
    cv::resize(m, r, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
    m = r;
  }
  std::vector<float> out(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) out[static_cast<size_t>(y) * width + x] = m.at<float>(y, x);
  return out;
}

geometry::CornerLayout rescale_corners(const geometry::CornerLayout& l, int width, int height) {
  geometry::CornerLayout out;
  out.width = width;
  out.height = height;
  const double sx = double(width) / l.width, sy = double(height) / l.height;
  for (const auto& c : l.corners)
    out.corners.push_back({(c.x + 0.5) * sx - 0.5, (c.y_ceil + 0.5) * sy - 0.5, (c.y_floor + 0.5) * sy - 0.5});
  return out;
}

namespace {

// `zind_data.json#pano_15[/layout_raw]`: the file and the pano's layout, or nullopt for a plain path.
struct ZindSelector {
  std::string file, pano, layout = "layout_visible";
};
std::optional<ZindSelector> zind_selector(const std::string& path) {
  const size_t hash = path.rfind('#');
  if (hash == std::string::npos) return std::nullopt;
  ZindSelector z;
  z.file = path.substr(0, hash);
  z.pano = path.substr(hash + 1);
  const size_t slash = z.pano.find('/');
  if (slash != std::string::npos) {
    z.layout = z.pano.substr(slash + 1);
    z.pano.resize(slash);
  }
  if (z.pano.empty())
    throw Error(ErrorKind::BadFile, "layout '" + path + "': '#' must be followed by a ZInD pano key (pano_15)");
  return z;
}

}  // namespace

geometry::CornerLayout read_gt_layout(const std::string& path, int image_width, int image_height, int width,
                                      int height) {
  if (const auto z = zind_selector(path)) {
    std::error_code ec;
    if (!fs::is_regular_file(z->file, ec)) throw Error(ErrorKind::BadFile, "layout '" + z->file + "' does not exist");
    const auto d = geometry::read_zind_layout(z->file, z->pano, z->layout);
    return geometry::corners_from_floor_plan(d.plan, d.camera_height, d.ceiling_distance, width, height);
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(ErrorKind::BadFile, "layout '" + path + "' does not exist");
  const std::string ext = fs::path(path).extension().string();
  try {
    if (ext == ".json" || ext == ".JSON") {
      std::ifstream f(path);
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(f);
      } catch (const std::exception& ex) {
        throw Error(ErrorKind::BadFile, "layout '" + path + "' is not valid JSON: " + ex.what());
      }
      if (j.contains("uv")) return geometry::from_uv_json(j, width, height);
      if (j.contains("layoutPoints")) {
        const auto d = geometry::read_matterport_layout(path);
        return geometry::corners_from_floor_plan(d.plan, d.camera_height, d.ceiling_distance, width, height);
      }
      throw Error(ErrorKind::BadFile, "layout '" + path + "': a JSON layout needs \"uv\" (HorizonNet) or "
                                      "\"layoutPoints\" (MatterportLayout)");
    }
    return rescale_corners(geometry::read_cor_txt(path, image_width, image_height), width, height);
  } catch (const Error& e) {
    const std::string msg = e.what();
    throw Error(ErrorKind::BadFile, msg.find(path) == std::string::npos ? "layout '" + path + "': " + msg : msg);
  }
}

}  // namespace pagc::cli
