#pragma once
// Exact area of the intersection of two simple (possibly non-convex) polygons, for layout IoU.
// Both polygons are ear-clipped into triangles; the intersection area is the sum of the
// convex–convex (Sutherland–Hodgman) intersections of every triangle pair. The triangles of a
// polygon tile it without overlap, so the sum is exact up to rounding, and shared or collinear
// edges (the usual case for two layouts of one room) need no special handling.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace pagc::geometry {

using Polygon2 = std::vector<Eigen::Vector2d>;
using Triangle2 = std::array<Eigen::Vector2d, 3>;

double polygon_signed_area(const Polygon2& p);
double polygon_area(const Polygon2& p);  // |signed area|

// ≥ 3 distinct vertices, non-zero area, no two non-adjacent edges touching, no adjacent edges
// folding back on each other (shapely's is_valid for a polygon without holes).
bool is_simple_polygon(const Polygon2& p);

// Triangulation of a simple polygon (any orientation); triangles are counter-clockwise.
std::vector<Triangle2> triangulate_polygon(const Polygon2& p);

// Area of the intersection of two convex polygons given counter-clockwise.
double convex_intersection_area(const Polygon2& a, const Polygon2& b);

// Both must be simple; throws pagc::Error otherwise.
double intersection_area(const Polygon2& a, const Polygon2& b);

}  // namespace pagc::geometry
