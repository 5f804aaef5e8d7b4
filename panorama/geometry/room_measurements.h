#pragma once
// Room numbers from a floor-plan polygon and the two plane distances: what a user of a metric
// layout asks first (how high, how big, how long is each wall, where are the corners).
//
// Frame: the camera frame of docs/spec/GEOMETRY.md §1.2, metres, camera at the origin: x right, y DOWN,
// z forward (θ = 0, the image's centre column). The floor is the plane y = +h_c, the ceiling
// y = −h_u, so a floor corner is (x_k, +h_c, z_k) and a ceiling corner (x_k, −h_u, z_k), with
// (x_k, z_k) the polygon's vertex k (floor-plan coordinates (x_c, z_c)).
#include <Eigen/Core>
#include <vector>

#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {

struct RoomMeasurements {
  double camera_height = 0.0;     // h_c, camera to floor
  double ceiling_distance = 0.0;  // h_u, camera to ceiling
  double ceiling_height = 0.0;    // h_c + h_u, floor to ceiling
  double floor_area = 0.0;        // |shoelace area| of the polygon, m²
  double perimeter = 0.0;         // Σ wall lengths, m
  std::vector<double> wall_lengths;              // wall k joins corner k to corner k+1 (cyclic)
  std::vector<Eigen::Vector3d> floor_corners;    // (x_k, +h_c, z_k)
  std::vector<Eigen::Vector3d> ceiling_corners;  // (x_k, −h_u, z_k)
};

// plan: metric floor plan (e.g. LayoutDecodeResult::metric_plan(h_c)), ≥ 3 finite vertices, the
// corners in the order given. Throws Error(InvalidArgument) on fewer vertices, a non-finite
// vertex, or h_c, h_u not finite and > 0.
RoomMeasurements measure_room(const FloorPlan& plan, double h_c, double h_u);

}  // namespace pagc::geometry
