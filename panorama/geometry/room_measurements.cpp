#include "panorama/geometry/room_measurements.h"

#include <cmath>
#include <string>

#include "base/error.h"

namespace pagc::geometry {

RoomMeasurements measure_room(const FloorPlan& plan, double h_c, double h_u) {
  if (plan.size() < 3)
    throw Error(ErrorKind::InvalidArgument,
                "room measurements: the floor plan has " + std::to_string(plan.size()) + " corners, need >= 3");
  for (const auto& v : plan)
    if (!v.allFinite()) throw Error(ErrorKind::InvalidArgument, "room measurements: a floor-plan corner is not finite");
  if (!(std::isfinite(h_c) && h_c > 0.0 && std::isfinite(h_u) && h_u > 0.0))
    throw Error(ErrorKind::InvalidArgument, "room measurements: camera height and ceiling distance must be finite and > 0");
  RoomMeasurements m;
  m.camera_height = h_c;
  m.ceiling_distance = h_u;
  m.ceiling_height = h_c + h_u;
  m.floor_area = std::abs(signed_area(plan));
  const size_t n = plan.size();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = plan[k];
    const double len = (plan[(k + 1) % n] - a).norm();
    m.wall_lengths.push_back(len);
    m.perimeter += len;
    m.floor_corners.emplace_back(a.x(), h_c, a.y());
    m.ceiling_corners.emplace_back(a.x(), -h_u, a.y());
  }
  return m;
}

}  // namespace pagc::geometry
