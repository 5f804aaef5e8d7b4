#pragma once
// Floor-plan polygons in camera coordinates (x_c, z_c), metres or any consistent unit, camera at
// the origin (docs/spec/GEOMETRY.md §1.2, §3.3 mode P, §3.7).
//
// ρ(x) is the first hit of the column's horizontal ray u = (sin θ, cos θ) on the polygon's edges:
//   den = u × e (skip |den| < 1e-12), t = (a × e)/den, s = (a × u)/den, p × q = p_X q_Z − p_Z q_X
//   hit iff t > 0 and −1e-6 ≤ s ≤ 1 + 1e-6; ρ = min t; no hit → +∞.
// That is the nearest visible wall, so non-convex rooms and occluded corners need nothing else.
#include <Eigen/Core>
#include <vector>

#include "panorama/geometry/prism_depth.h"

namespace pagc::geometry {

using FloorPlan = std::vector<Eigen::Vector2d>;  // vertices (x_c, z_c), either orientation

struct WallHit {
  double t;   // range along the ray; +∞ when nothing is hit
  int edge;   // index k of the edge v_k → v_{k+1}; −1 when nothing is hit
};

WallHit first_wall_hit(const FloorPlan& poly, double theta);

// ρ(x) for every column of a W-wide panorama (+∞ where no edge is hit).
std::vector<double> wall_range_per_column(const FloorPlan& poly, int width);

// Crossing-number test: is the camera (origin) strictly inside? A point on an edge is outside.
bool contains_origin(const FloorPlan& poly);
bool contains_point(const FloorPlan& poly, const Eigen::Vector2d& p);

// Shoelace area with (X, Y) = (x_c, z_c): negative for HorizonNet order (θ increasing).
double signed_area(const FloorPlan& poly);

// Adds `yaw` radians to every vertex azimuth: (x, z) → (cos·x + sin·z, −sin·x + cos·z).
FloorPlan rotate_floor_plan(const FloorPlan& poly, double yaw);
FloorPlan scale_floor_plan(const FloorPlan& poly, double s);

// Per-column boundaries of the room with floor at h_c below and ceiling at h_u above the camera:
//   φ_f = atan(h_c/ρ), φ_c = −atan(h_u/ρ); columns with no hit get NaN.
struct ColumnBoundaries {
  std::vector<double> phi_ceil;   // W, radians, < 0
  std::vector<double> phi_floor;  // W, radians, > 0
  std::vector<double> rho;        // W, the range that produced them
};
ColumnBoundaries render_boundaries(const FloorPlan& poly, double h_c, double h_u, int width);

// Background depth of the extruded polygon at W×H (the analytic renderer of T1).
PrismDepth render_room_depth(const FloorPlan& poly, double h_c, double h_u, int width, int height);

}  // namespace pagc::geometry
