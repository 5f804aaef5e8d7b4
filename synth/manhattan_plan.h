#pragma once
// Manhattan floor plans for the synthetic rooms and the 2-D tests the generator places things
// with. A plan is an axis-aligned rectangle [0, width] × [0, depth] in (X, Z) with
//   - corner notches: the rectangle [0, a] × [0, b] (mirrored to that corner) removed, which
//     adds 2 corners (L: one notch; T: two on one side; S: two diagonal ones);
//   - edge notches: a pocket cut into a side (U), which adds 4 corners.
// Vertices are listed counter-clockwise in (X, Z) (positive shoelace area, X·Z' − Z·X'), so the
// room lies to the left of every edge. The caller keeps notches apart (RoomGenerator does:
// corner notches ≤ 45 % of each side, pockets between them); make_manhattan_plan checks the
// result is simple and Manhattan and throws pagc::Error otherwise.
#include <Eigen/Core>
#include <array>

#include "panorama/geometry/room_polygon.h"

namespace pagc::synth {

struct CornerNotch {
  bool on = false;
  double along_x = 0.0, along_z = 0.0;  // size of the removed rectangle
};

struct EdgeNotch {
  bool on = false;
  double start = 0.0, end = 0.0;  // metres along the side from its first corner (CCW order)
  double depth = 0.0;             // how far the pocket reaches into the rectangle
};

// Corners in CCW order: 0 (0,0), 1 (width,0), 2 (width,depth), 3 (0,depth); side k runs from
// corner k to corner k+1.
geometry::FloorPlan make_manhattan_plan(double width, double depth,
                                        const std::array<CornerNotch, 4>& corners,
                                        const std::array<EdgeNotch, 4>& sides);

// Every edge axis-aligned with non-zero length, consecutive edges perpendicular.
bool is_manhattan(const geometry::FloorPlan& plan);

// Axis-aligned rectangle [lo, hi] (lo < hi) against the polygon, boundaries allowed to touch:
// inside ⇔ its open interior lies in the polygon's interior; outside ⇔ it misses the interior.
bool rect_inside_plan(const geometry::FloorPlan& plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
bool rect_outside_plan(const geometry::FloorPlan& plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
// Open interiors of two rectangles overlap.
bool rects_overlap(const Eigen::Vector2d& lo0, const Eigen::Vector2d& hi0, const Eigen::Vector2d& lo1,
                   const Eigen::Vector2d& hi1);

double distance_to_boundary(const geometry::FloorPlan& plan, const Eigen::Vector2d& p);
double distance_to_rect(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

}  // namespace pagc::synth
