#pragma once
// The analytic rooms of docs/spec/GEOMETRY.md §4.1, camera-centric (x_c, z_c) in metres, for tests and
// synthetic data. Vertices are listed as the spec lists them.
#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {

struct AnalyticRoom {
  FloorPlan plan;
  double h_c = 0.0;  // camera to floor
  double h_u = 0.0;  // camera to ceiling
};

// 4 m (x) × 5 m (z) × 2.8 m, camera 1.2 m from x_min and 1.9 m from z_min, h_c 1.5, h_u 1.3.
AnalyticRoom box_room();
// World [0,6]×[0,3] ∪ [0,3]×[0,6], camera at world (4.4, 1.3), h_c 1.55, h_u 1.15.
AnalyticRoom l_room();
// BOX with `yaw` radians added to every azimuth (BOX_YAW30 is yaw = 30°).
AnalyticRoom box_room_yawed(double yaw);

}  // namespace pagc::geometry
