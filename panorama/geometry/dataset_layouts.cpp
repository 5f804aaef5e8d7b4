#include "panorama/geometry/dataset_layouts.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/error.h"
#include "base/json_integer.h"

namespace pagc::geometry {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorKind::BadFile, "cannot open layout file " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

nlohmann::json parse_json(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw Error(ErrorKind::BadFile, "layout file " + name + " is not valid JSON: " + e.what());
  }
}

// A wall's point index: a whole number in [0, count), checked before any conversion
// (base/json_integer.h).
size_t point_index(const nlohmann::json& v, size_t count) {
  const auto i = count ? json_integer<size_t>(v, 0, count - 1) : std::nullopt;
  if (!i)
    throw Error(ErrorKind::BadFile, "wall point index " + v.dump() + " is not an index of the " + std::to_string(count) +
                                        " layout points");
  return *i;
}

// A layout a caller can use: >= 3 finite vertices, finite heights.
void check_layout(const DatasetLayout& l) {
  if (l.plan.size() < 3) throw Error(ErrorKind::BadFile, "fewer than 3 walls");
  for (const auto& v : l.plan)
    if (!v.allFinite()) throw Error(ErrorKind::BadFile, "a vertex is not finite");
  if (!std::isfinite(l.camera_height) || !std::isfinite(l.ceiling_distance))
    throw Error(ErrorKind::BadFile, "camera height or ceiling distance is not finite");
}

}  // namespace

DatasetLayout read_matterport_layout(const std::string& path) {
  return parse_matterport_layout(read_text(path), path);
}

DatasetLayout parse_matterport_layout(const std::string& text, const std::string& path) {
  const nlohmann::json j = parse_json(text, path);
  try {
    DatasetLayout out;
    out.camera_height = j.at("cameraHeight").get<double>();
    out.ceiling_distance = j.at("layoutHeight").get<double>() - out.camera_height;
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : j.at("layoutPoints").at("points"))
      pts.emplace_back(p.at("xyz").at(0).get<double>(), -p.at("xyz").at(2).get<double>());
    for (const auto& w : j.at("layoutWalls").at("walls"))
      out.plan.push_back(pts[point_index(w.at("pointsIdx").at(0), pts.size())]);
    check_layout(out);
    return out;
  } catch (const Error& e) {
    throw Error(ErrorKind::BadFile, "MatterportLayout file " + path + ": " + e.what());
  } catch (const std::exception& e) {
    throw Error(ErrorKind::BadFile, "MatterportLayout file " + path + ": " + e.what());
  }
}

DatasetLayout read_zind_layout(const std::string& path, const std::string& pano,
                               const std::string& layout) {
  return parse_zind_layout(read_text(path), path, pano, layout);
}

DatasetLayout parse_zind_layout(const std::string& text, const std::string& path, const std::string& pano,
                                const std::string& layout) {
  const nlohmann::json j = parse_json(text, path);
  try {
    for (const auto& [floor, rooms] : j.at("merger").items()) {
      const double mpc = j.at("scale_meters_per_coordinate").at(floor).get<double>();
      for (const auto& [cr, partials] : rooms.items())
        for (const auto& [pr, panos] : partials.items()) {
          if (!panos.contains(pano)) continue;
          const auto& p = panos.at(pano);
          const double m = p.at("floor_plan_transformation").at("scale").get<double>() * mpc;
          const double cam = p.at("camera_height").get<double>();
          DatasetLayout out;
          out.camera_height = cam * m;
          out.ceiling_distance = (p.at("ceiling_height").get<double>() - cam) * m;
          for (const auto& v : p.at(layout).at("vertices"))
            out.plan.emplace_back(-v.at(0).get<double>() * m, v.at(1).get<double>() * m);
          check_layout(out);
          return out;
        }
    }
  } catch (const std::exception& e) {
    throw Error(ErrorKind::BadFile, "ZInD file " + path + ": " + e.what());
  }
  throw Error(ErrorKind::BadFile, "ZInD file " + path + " has no " + pano);
}

}  // namespace pagc::geometry
