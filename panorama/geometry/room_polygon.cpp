#include "panorama/geometry/room_polygon.h"

#include <cmath>
#include <limits>

#include "base/error.h"

namespace pagc::geometry {
namespace {

double cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  return p.x() * q.y() - p.y() * q.x();
}

constexpr double kParallel = 1e-12;
constexpr double kEdgeSlack = 1e-6;

}  // namespace

WallHit first_wall_hit(const FloorPlan& poly, double theta) {
  WallHit best{std::numeric_limits<double>::infinity(), -1};
  const Eigen::Vector2d u = floor_direction(theta);
  const size_t n = poly.size();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = poly[k];
    const Eigen::Vector2d e = poly[(k + 1) % n] - a;
    const double den = cross(u, e);
    if (std::abs(den) < kParallel) continue;
    const double t = cross(a, e) / den;
    const double s = cross(a, u) / den;
    if (t > 0.0 && s >= -kEdgeSlack && s <= 1.0 + kEdgeSlack && t < best.t)
      best = {t, static_cast<int>(k)};
  }
  return best;
}

std::vector<double> wall_range_per_column(const FloorPlan& poly, int width) {
  if (poly.size() < 3) throw Error(ErrorKind::InvalidArgument, "floor plan needs >= 3 vertices");
  std::vector<double> rho(width);
  for (int x = 0; x < width; ++x) rho[x] = first_wall_hit(poly, longitude(x, width)).t;
  return rho;
}

bool contains_point(const FloorPlan& poly, const Eigen::Vector2d& p) {
  const size_t n = poly.size();
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d a = poly[j] - p, b = poly[i] - p;
    // On an edge: collinear and between the endpoints → not strictly inside.
    const double cr = cross(a, b);
    if (std::abs(cr) <= 1e-12 * (a.norm() + b.norm()) * (a.norm() + b.norm()) && a.dot(b) <= 0.0)
      return false;
    if ((a.y() > 0.0) != (b.y() > 0.0)) {
      const double x_at = a.x() + (0.0 - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x_at > 0.0) inside = !inside;
    }
  }
  return inside;
}

bool contains_origin(const FloorPlan& poly) { return contains_point(poly, {0.0, 0.0}); }

double signed_area(const FloorPlan& poly) {
  double a = 0.0;
  const size_t n = poly.size();
  for (size_t k = 0; k < n; ++k) a += cross(poly[k], poly[(k + 1) % n]);
  return 0.5 * a;
}

FloorPlan rotate_floor_plan(const FloorPlan& poly, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  FloorPlan out;
  out.reserve(poly.size());
  for (const auto& v : poly) out.emplace_back(c * v.x() + s * v.y(), -s * v.x() + c * v.y());
  return out;
}

FloorPlan scale_floor_plan(const FloorPlan& poly, double s) {
  FloorPlan out;
  out.reserve(poly.size());
  for (const auto& v : poly) out.push_back(s * v);
  return out;
}

ColumnBoundaries render_boundaries(const FloorPlan& poly, double h_c, double h_u, int width) {
  ColumnBoundaries b;
  b.rho = wall_range_per_column(poly, width);
  b.phi_ceil.resize(width);
  b.phi_floor.resize(width);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int x = 0; x < width; ++x) {
    const double r = b.rho[x];
    const bool ok = std::isfinite(r);
    b.phi_floor[x] = ok ? std::atan(h_c / r) : nan;
    b.phi_ceil[x] = ok ? -std::atan(h_u / r) : nan;
  }
  return b;
}

PrismDepth render_room_depth(const FloorPlan& poly, double h_c, double h_u, int width, int height) {
  return render_prism_depth(wall_range_per_column(poly, width), h_c, h_u, height);
}

}  // namespace pagc::geometry
