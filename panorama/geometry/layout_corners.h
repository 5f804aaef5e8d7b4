#pragma once
// Room corners in HorizonNet's format (docs/spec/GEOMETRY.md §2.2, §2.3, §2.5) and conversions.
//
// A corner is a wall–wall junction seen at continuous column x (index coordinates, pixel i's
// centre at i) with its ceiling row y_ceil and floor row y_floor. `cor_id` is HorizonNet's 2N×2
// list: ceiling point k, then floor point k, x increasing along the polygon (occluded corners
// make it decrease temporarily), rolled so the minimum-x corner comes first.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {

struct LayoutCorner {
  double x = 0.0;        // column
  double y_ceil = 0.0;   // row of the ceiling corner
  double y_floor = 0.0;  // row of the floor corner
};

struct CornerLayout {
  int width = 1024, height = 512;
  std::vector<LayoutCorner> corners;
};

std::vector<Eigen::Vector2d> to_cor_id(const CornerLayout& layout);
// Pairs must share x (gravity-aligned); throws otherwise.
CornerLayout from_cor_id(const std::vector<Eigen::Vector2d>& cor_id, int width, int height);
// HorizonNet label_cor text: one "x y" line per point (blank lines allowed), 2N points as
// ceiling/floor pairs sharing x, ceiling first. Throws Error(BadFile) naming `name` and the line:
// a line that is not two numbers, a value not finite or outside the panorama (one pixel of
// slack), an odd count or fewer than 3 corners, a pair not sharing x or with the ceiling point
// not above the floor point, more than 4096 corners.
CornerLayout parse_cor_txt(const std::string& text, int width, int height, const std::string& name = "(text)");
CornerLayout read_cor_txt(const std::string& path, int width, int height);

// HorizonNet inference JSON: {"z0", "z1", "uv": [[x/W, y/H], ...]} (ceiling point first).
nlohmann::json to_uv_json(const CornerLayout& layout, double z0, double z1);
// Throws Error(BadFile) on a missing "uv" array or an entry that is not [u, v].
CornerLayout from_uv_json(const nlohmann::json& j, int width, int height);

// Projects the polygon's vertices (metres, camera at origin) into HorizonNet order.
CornerLayout corners_from_floor_plan(const FloorPlan& poly, double h_c, double h_u, int width,
                                     int height);

// §2.5: floor corner k → ρ_k = h_c / tan φ(y_floor,k), (x_c, z_c) = ρ_k (sin θ_k, cos θ_k).
FloorPlan floor_plan_from_corners(const CornerLayout& layout, double h_c);

// Per-column boundaries from corners with HorizonNet cor_2_1d semantics (§2.3): every integer
// column between consecutive corners (the short way round) is intersected exactly with the
// ceiling (resp. floor) line; the nearest wall wins (smallest ceiling row, largest floor row);
// uncovered columns are filled by periodic linear interpolation of rows.
struct CornerBoundaries {
  std::vector<double> phi_ceil, phi_floor;  // W, radians
};
CornerBoundaries boundaries_from_corners(const CornerLayout& layout);

}  // namespace pagc::geometry
