#include "panorama/output/summary_json.h"

#include <cmath>

#include "base/error.h"
#include "base/atomic_file.h"

namespace pagc::output {

const char* const kRoomAxes =
    "camera frame, metres, camera at the origin: x right, y down (floor at y = +camera_height_m, ceiling at "
    "y = -ceiling_distance_m), z forward (the image's centre column); wall k joins corner k to corner k+1";

namespace {

using ojson = nlohmann::ordered_json;

void put(ojson& j, const char* key, const std::string& v) {
  if (!v.empty()) j[key] = v;
}
void put(ojson& j, const char* key, const std::optional<int>& v) {
  if (v) j[key] = *v;
}
void put(ojson& j, const char* key, const std::optional<bool>& v) {
  if (v) j[key] = *v;
}
void put(ojson& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = std::isfinite(*v) ? ojson(*v) : ojson(nullptr);
}
void put_group(ojson& j, const char* key, ojson group) {
  if (!group.empty()) j[key] = std::move(group);
}

// The camera height's source as summary.json names it: "fused", "pose", "geometry" or "none".
const char* height_source_name(geometry::HeightSource s, bool has_layout, bool has_pose) {
  if (!has_layout) return has_pose ? "pose" : "none";
  switch (s) {
    case geometry::HeightSource::Fused: return "fused";
    case geometry::HeightSource::PoseOnly: return "pose";
    case geometry::HeightSource::GeometryOnly: return "geometry";
    case geometry::HeightSource::None: break;
  }
  return "none";
}

// The h_u chain's source as summary.json names it: "kappa", "depth", "pose" or "none".
const char* ceiling_source_name(geometry::CeilingSource s) {
  switch (s) {
    case geometry::CeilingSource::Kappa: return "kappa";
    case geometry::CeilingSource::Depth: return "depth";
    case geometry::CeilingSource::Pose: return "pose";
    case geometry::CeilingSource::None: break;
  }
  return "none";
}

}  // namespace

nlohmann::ordered_json make_summary_json(const InferenceSummary& s, const Result* result) {
  // The heights both height groups and "metric_scale" report: the network's own.
  std::optional<HeightEstimates> estimates = s.network_heights;
  if (!estimates && result) estimates = height_estimates(*result);
  ojson j;
  j["format"] = "pagc-summary/1";
  {
    ojson g = ojson::object();
    put(g, "path", s.image_path);
    put(g, "width", s.image_width);
    put(g, "height", s.image_height);
    put_group(j, "image", g);
  }
  {
    ojson g = ojson::object();
    put(g, "width", s.input_width);
    put(g, "height", s.input_height);
    put_group(j, "input", g);
  }
  {
    // The grid the per-pixel files are written at and how they got there; a partial panorama's band.
    if (!s.output.is_null()) j["output"] = ojson::parse(s.output.dump());
    if (!s.valid_band.is_null()) j["valid_band"] = ojson::parse(s.valid_band.dump());
  }
  {
    ojson g = ojson::object();
    put(g, "path", s.model_path);
    put(g, "name", s.model_name);
    put(g, "variant", s.model_variant);
    put_group(j, "model", g);
  }
  put(j, "device", s.device);
  put(j, "precision", s.precision);
  if (result) {
    const Result& r = *result;
    const HeightEstimates& e = *estimates;
    const bool has_layout = r.layout.has_value();
    ojson g = ojson::object();
    put(g, "value", std::optional<double>(e.camera_height));  // NaN is written as null
    put(g, "pose", e.pose_camera_height);
    put(g, "geometry", e.geometric_camera_height);
    put(g, "source", std::string(height_source_name(r.height_source, has_layout, e.pose_camera_height.has_value())));
    if (has_layout) put(g, "valid_columns", std::optional<int>(r.columns_used));
    put_group(j, "camera_height_m", g);
    ojson c = ojson::object();
    put(c, "value", std::optional<double>(e.ceiling_distance));
    put(c, "pose", e.pose_ceiling_distance);
    put(c, "geometry", e.geometric_ceiling_distance);
    put(c, "kappa", r.kappa);
    put(c, "source", std::string(ceiling_source_name(r.ceiling_source)));
    put_group(j, "ceiling_distance_m", c);
  }
  {
    ojson g = ojson::object();
    put(g, "factor", s.scale_factor);
    put(g, "camera_height_given_m", s.scale_camera_height_given_m);
    if (s.scale_camera_height_given_m && estimates)
      put(g, "camera_height_estimated_m", std::optional<double>(estimates->camera_height));
    if (s.scale_factor)
      g["note"] = s.scale_camera_height_given_m
                      ? "metric outputs and 'room' are rescaled by factor = given / estimated camera height"
                      : "metric outputs are in the network's own scale (no --camera-height)";
    put_group(j, "metric_scale", g);
  }
  {
    ojson g = ojson::object();
    put(g, "mode", s.layout_mode);
    if (result && result->layout) {
      const DecodedLayout& d = result->layout->decoded;
      put(g, "valid", std::optional<bool>(d.valid));
      put(g, "corners", std::optional<int>(static_cast<int>(d.corners.corners.size())));
      put(g, "note", d.note);
    }
    put(g, "shape", s.layout_shape);
    put(g, "corner_threshold", s.layout_corner_threshold);
    put(g, "corner_threshold_source", s.layout_corner_threshold_source);
    put(g, "corner_window", s.layout_corner_window);
    put(g, "yaw", s.layout_yaw);
    put_group(j, "layout", g);
  }
  {
    ojson g = ojson::object();
    put(g, "weight_max", s.fusion_weight_max);
    put(g, "weight_max_source", s.fusion_weight_max_source);
    put_group(j, "fusion", g);
  }
  if (s.room) {
    const geometry::RoomMeasurements& m = *s.room;
    const auto num = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
    const auto points = [&](const std::vector<Eigen::Vector3d>& pts) {
      ojson a = ojson::array();
      for (const auto& p : pts) a.push_back({num(p.x()), num(p.y()), num(p.z())});
      return a;
    };
    ojson g;
    g["axes"] = kRoomAxes;
    g["camera_height_m"] = num(m.camera_height);
    g["ceiling_distance_m"] = num(m.ceiling_distance);
    g["ceiling_height_m"] = num(m.ceiling_height);
    g["floor_area_m2"] = num(m.floor_area);
    g["perimeter_m"] = num(m.perimeter);
    ojson walls = ojson::array();
    for (double l : m.wall_lengths) walls.push_back(num(l));
    g["wall_lengths_m"] = walls;
    g["floor_corners_m"] = points(m.floor_corners);
    g["ceiling_corners_m"] = points(m.ceiling_corners);
    j["room"] = std::move(g);
  }
  {
    ojson g = ojson::object();
    for (const auto& [stage, ms] : s.timings_ms) put(g, stage.c_str(), std::optional<double>(ms));
    put(g, "total", s.total_ms);
    put_group(j, "timings_ms", g);
  }
  {
    ojson g = ojson::object();
    for (const auto& [kind, path] : s.outputs) g[kind] = path;
    put_group(j, "outputs", g);
  }
  if (!s.warnings.empty()) j["warnings"] = s.warnings;
  ojson extra = s.extra.is_null() ? ojson() : ojson::parse(s.extra.dump());
  if (result) extra["used_polygon"] = result->used_polygon;
  if (!extra.is_null()) j["extra"] = std::move(extra);
  return j;
}

void write_summary_json(const std::string& path, const InferenceSummary& s, const Result* result) {
  std::string text;
  try {
    text = make_summary_json(s, result).dump(2) + "\n";
  } catch (const nlohmann::json::exception& e) {  // invalid UTF-8 in a string field
    throw Error(ErrorKind::InvalidArgument, "summary JSON '" + path + "': cannot encode: " + e.what());
  }
  write_file_atomic(path, text);
}

}  // namespace pagc::output
