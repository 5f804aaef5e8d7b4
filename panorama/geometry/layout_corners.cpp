#include "panorama/geometry/layout_corners.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "base/error.h"

namespace pagc::geometry {
namespace {

double cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  return p.x() * q.y() - p.y() * q.x();
}

void roll_min_x_first(std::vector<LayoutCorner>& c) {
  if (c.empty()) return;
  auto it = std::min_element(c.begin(), c.end(),
                             [](const LayoutCorner& a, const LayoutCorner& b) { return a.x < b.x; });
  std::rotate(c.begin(), it, c.end());
}

// Point of a boundary corner on the plane at unit distance (|height| = 1) from the camera.
Eigen::Vector2d unit_plane_point(double x, double y, int width, int height) {
  const double th = longitude(x, width);
  const double ph = latitude(y, height);
  const double r = 1.0 / std::tan(std::abs(ph));
  return r * floor_direction(th);
}

// One boundary with cor_2_1d semantics; for the ceiling the nearest wall has the smaller row.
std::vector<double> boundary_rows(const std::vector<Eigen::Vector2d>& pts, int width, int height,
                                  bool ceiling) {
  std::map<double, double> samples;  // x → row, nearest kept
  auto add = [&](double x, double row) {
    double xm = std::fmod(x, static_cast<double>(width));
    if (xm < 0) xm += width;
    auto it = samples.find(xm);
    if (it == samples.end()) samples.emplace(xm, row);
    else if (ceiling ? row < it->second : row > it->second) it->second = row;
  };
  const size_t n = pts.size();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& p1 = pts[k];
    const Eigen::Vector2d& p2 = pts[(k + 1) % n];
    if (p1.x() == p2.x()) {  // same column: both points enter as samples
      add(p1.x(), p1.y());
      add(p2.x(), p2.y());
      continue;
    }
    const Eigen::Vector2d a = unit_plane_point(p1.x(), p1.y(), width, height);
    const Eigen::Vector2d b = unit_plane_point(p2.x(), p2.y(), width, height);
    const Eigen::Vector2d e = b - a;
    long c0, c1;
    if (std::abs(p1.x() - p2.x()) < width / 2.0) {
      c0 = static_cast<long>(std::ceil(std::min(p1.x(), p2.x())));
      c1 = static_cast<long>(std::floor(std::max(p1.x(), p2.x())));
    } else {
      c0 = static_cast<long>(std::ceil(std::max(p1.x(), p2.x())));
      c1 = static_cast<long>(std::floor(std::min(p1.x(), p2.x()) + width));
    }
    for (long c = c0; c <= c1; ++c) {
      const int col = wrap_column(static_cast<int>(c), width);
      const Eigen::Vector2d u = floor_direction(longitude(col, width));
      const double den = cross(u, e);
      if (std::abs(den) < 1e-15) continue;
      const double t = cross(a, e) / den;
      if (!(t > 0.0)) continue;
      const double phi = ceiling ? -std::atan(1.0 / t) : std::atan(1.0 / t);
      add(col, row_of(phi, height));
    }
  }
  if (samples.empty())
    throw Error(ErrorKind::InvalidArgument, "boundaries_from_corners: no boundary sample");
  std::vector<double> xs, ys;
  for (const auto& [x, y] : samples) { xs.push_back(x); ys.push_back(y); }
  std::vector<double> rows(width);
  const size_t m = xs.size();
  for (int q = 0; q < width; ++q) {
    // periodic interpolation between the neighbouring samples
    const auto it = std::lower_bound(xs.begin(), xs.end(), static_cast<double>(q));
    size_t hi = static_cast<size_t>(it - xs.begin());
    if (hi < m && xs[hi] == q) { rows[q] = ys[hi]; continue; }
    double x0, y0, x1, y1;
    if (hi == 0) { x0 = xs[m - 1] - width; y0 = ys[m - 1]; x1 = xs[0]; y1 = ys[0]; }
    else if (hi == m) { x0 = xs[m - 1]; y0 = ys[m - 1]; x1 = xs[0] + width; y1 = ys[0]; }
    else { x0 = xs[hi - 1]; y0 = ys[hi - 1]; x1 = xs[hi]; y1 = ys[hi]; }
    rows[q] = x1 == x0 ? y0 : y0 + (y1 - y0) * (q - x0) / (x1 - x0);
  }
  return rows;
}

}  // namespace

std::vector<Eigen::Vector2d> to_cor_id(const CornerLayout& layout) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(2 * layout.corners.size());
  for (const auto& c : layout.corners) {
    out.emplace_back(c.x, c.y_ceil);
    out.emplace_back(c.x, c.y_floor);
  }
  return out;
}

CornerLayout from_cor_id(const std::vector<Eigen::Vector2d>& cor, int width, int height) {
  if (cor.size() < 6 || cor.size() % 2)
    throw Error(ErrorKind::InvalidArgument,
                "cor_id needs an even number (>= 6) of points: ceiling/floor pairs");
  CornerLayout l;
  l.width = width;
  l.height = height;
  for (size_t k = 0; k < cor.size(); k += 2) {
    if (!cor[k].allFinite() || !cor[k + 1].allFinite())
      throw Error(ErrorKind::InvalidArgument, "cor_id: point " + std::to_string(k) + " is not finite");
    if (std::abs(cor[k].x() - cor[k + 1].x()) > 1e-3)
      throw Error(ErrorKind::InvalidArgument,
                  "cor_id: ceiling and floor points of a corner must share x (gravity-aligned)");
    l.corners.push_back({cor[k].x(), cor[k].y(), cor[k + 1].y()});
  }
  return l;
}

CornerLayout parse_cor_txt(const std::string& text, int width, int height, const std::string& name) {
  if (width < 1 || height < 1)
    throw Error(ErrorKind::InvalidArgument, "corner file " + name + ": panorama size " + std::to_string(width) +
                                                "x" + std::to_string(height) + " is not positive");
  std::vector<Eigen::Vector2d> pts;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
    std::istringstream is(line);
    double x, y;
    std::string rest;
    if (!(is >> x >> y) || (is >> rest))
      throw Error(ErrorKind::BadFile, "corner file " + name + " line " + std::to_string(line_no) +
                                          ": expected two numbers 'x y'");
    // Index coordinates, with a pixel of slack for the +1/2 px shift of HoHoNet's converter.
    if (!std::isfinite(x) || !std::isfinite(y) || x < -1.0 || x > width + 1.0 || y < -1.0 || y > height + 1.0)
      throw Error(ErrorKind::BadFile, "corner file " + name + " line " + std::to_string(line_no) +
                                          ": point outside the " + std::to_string(width) + "x" +
                                          std::to_string(height) + " panorama");
    if (pts.size() >= 2 * 4096)
      throw Error(ErrorKind::BadFile, "corner file " + name + " has more than 4096 corners");
    pts.emplace_back(x, y);
  }
  try {
    CornerLayout l = from_cor_id(pts, width, height);
    for (size_t k = 0; k < l.corners.size(); ++k)
      if (!(l.corners[k].y_ceil < l.corners[k].y_floor))
        throw Error(ErrorKind::BadFile, "corner " + std::to_string(k) +
                                            ": the ceiling point (first of the pair) must be above the floor point");
    return l;
  } catch (const Error& e) {
    throw Error(ErrorKind::BadFile, "corner file " + name + ": " + e.what());
  }
}

CornerLayout read_cor_txt(const std::string& path, int width, int height) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorKind::BadFile, "cannot open corner file " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_cor_txt(ss.str(), width, height, path);
}

nlohmann::json to_uv_json(const CornerLayout& layout, double z0, double z1) {
  nlohmann::json uv = nlohmann::json::array();
  for (const auto& p : to_cor_id(layout))
    uv.push_back({p.x() / layout.width, p.y() / layout.height});
  return {{"z0", z0}, {"z1", z1}, {"uv", uv}};
}

CornerLayout from_uv_json(const nlohmann::json& j, int width, int height) {
  if (!j.is_object() || !j.contains("uv") || !j["uv"].is_array())
    throw Error(ErrorKind::BadFile, "layout JSON: missing \"uv\" array");
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : j["uv"]) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw Error(ErrorKind::BadFile, "layout JSON: \"uv\" entry " + std::to_string(pts.size()) +
                                          " is not a pair of numbers [u, v]");
    pts.emplace_back(p[0].get<double>() * width, p[1].get<double>() * height);
  }
  return from_cor_id(pts, width, height);
}

CornerLayout corners_from_floor_plan(const FloorPlan& poly, double h_c, double h_u, int width,
                                     int height) {
  FloorPlan p = poly;
  if (signed_area(p) > 0.0) std::reverse(p.begin(), p.end());  // θ increasing
  CornerLayout l;
  l.width = width;
  l.height = height;
  for (const auto& v : p) {
    const double rho = v.norm();
    const double th = std::atan2(v.x(), v.y());
    l.corners.push_back({column_of(th, width), row_of(-std::atan(h_u / rho), height),
                         row_of(std::atan(h_c / rho), height)});
  }
  roll_min_x_first(l.corners);
  return l;
}

FloorPlan floor_plan_from_corners(const CornerLayout& layout, double h_c) {
  FloorPlan p;
  for (const auto& c : layout.corners) {
    const double rho = h_c / std::tan(latitude(c.y_floor, layout.height));
    p.push_back(rho * floor_direction(longitude(c.x, layout.width)));
  }
  return p;
}

CornerBoundaries boundaries_from_corners(const CornerLayout& layout) {
  if (layout.corners.size() < 3)
    throw Error(ErrorKind::InvalidArgument, "boundaries_from_corners: need >= 3 corners");
  if (layout.width < 1 || layout.height < 1)
    throw Error(ErrorKind::InvalidArgument, "boundaries_from_corners: panorama size is not positive");
  // Columns are walked between corners: keep x near the panorama (no unbounded loop or overflow).
  for (const auto& c : layout.corners)
    if (!std::isfinite(c.x) || !std::isfinite(c.y_ceil) || !std::isfinite(c.y_floor) || c.x < -layout.width ||
        c.x > 2.0 * layout.width)
      throw Error(ErrorKind::InvalidArgument, "boundaries_from_corners: a corner is not finite or lies outside the panorama");
  std::vector<Eigen::Vector2d> ceil_pts, floor_pts;
  for (const auto& c : layout.corners) {
    ceil_pts.emplace_back(c.x, c.y_ceil);
    floor_pts.emplace_back(c.x, c.y_floor);
  }
  const int w = layout.width, h = layout.height;
  const std::vector<double> rc = boundary_rows(ceil_pts, w, h, true);
  const std::vector<double> rf = boundary_rows(floor_pts, w, h, false);
  CornerBoundaries b;
  b.phi_ceil.resize(w);
  b.phi_floor.resize(w);
  for (int x = 0; x < w; ++x) {
    b.phi_ceil[x] = latitude(rc[x], h);
    b.phi_floor[x] = latitude(rf[x], h);
  }
  return b;
}

}  // namespace pagc::geometry
