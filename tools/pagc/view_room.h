#pragma once
// The room of the `pagc view` page, from what `pagc infer` wrote: the decoded corners' floor plan
// (layout.json "decode"."floor_plan_unit", [x_c, z_c] in units of h_c) scaled by the camera height
// h_c, extruded from the floor plane y = +h_c up to the ceiling plane y = −h_u (docs/spec/GEOMETRY.md §1.2,
// y down; h_c and h_u from summary.json, the values the fusion used). The page triangulates it.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace pagc::cli {

struct ViewRoom {
  std::vector<std::pair<double, double>> floor_plan_m;  // (x_c, z_c) per corner, metres, in order
  double floor_y_m = 0;    // +h_c
  double ceiling_y_m = 0;  // −h_u
};

struct ViewRoomResult {
  std::optional<ViewRoom> room;
  std::string missing;  // why there is no room (when room is empty)
};

// layout: the parsed layout.json; camera_height_m, ceiling_distance_m: summary values (NaN when
// absent or null).
ViewRoomResult make_view_room(const nlohmann::json& layout, double camera_height_m, double ceiling_distance_m);

}  // namespace pagc::cli
