#include "panorama/geometry/analytic_scenes.h"

namespace pagc::geometry {

AnalyticRoom box_room() {
  return {{{-1.2, -1.9}, {2.8, -1.9}, {2.8, 3.1}, {-1.2, 3.1}}, 1.5, 1.3};
}

AnalyticRoom l_room() {
  return {{{-4.4, -1.3}, {1.6, -1.3}, {1.6, 1.7}, {-1.4, 1.7}, {-1.4, 4.7}, {-4.4, 4.7}},
          1.55,
          1.15};
}

AnalyticRoom box_room_yawed(double yaw) {
  AnalyticRoom r = box_room();
  r.plan = rotate_floor_plan(r.plan, yaw);
  return r;
}

}  // namespace pagc::geometry
