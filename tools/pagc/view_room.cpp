#include "tools/pagc/view_room.h"

#include <cmath>

namespace pagc::cli {

ViewRoomResult make_view_room(const nlohmann::json& layout, double camera_height_m, double ceiling_distance_m) {
  ViewRoomResult r;
  const auto decode = layout.find("decode");
  if (decode == layout.end() || !decode->is_object()) {
    r.missing = "the layout file has no decoded layout";
    return r;
  }
  if (!decode->value("valid", false)) {
    const std::string note = decode->value("note", std::string());
    r.missing = "the decoded layout is not valid" + (note.empty() ? std::string() : " (" + note + ")");
    return r;
  }
  if (!std::isfinite(camera_height_m) || camera_height_m <= 0) {
    r.missing = "the camera height is undefined";
    return r;
  }
  if (!std::isfinite(ceiling_distance_m) || ceiling_distance_m <= 0) {
    r.missing = "the ceiling distance is undefined";
    return r;
  }
  const auto plan = decode->find("floor_plan_unit");
  if (plan == decode->end() || !plan->is_array() || plan->size() < 3) {
    r.missing = "the decoded layout has fewer than 3 floor-plan corners";
    return r;
  }
  ViewRoom room;
  for (const auto& c : *plan) {
    if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number()) {
      r.missing = "the layout file's floor plan is malformed";
      return r;
    }
    room.floor_plan_m.emplace_back(c[0].get<double>() * camera_height_m, c[1].get<double>() * camera_height_m);
  }
  room.floor_y_m = camera_height_m;
  room.ceiling_y_m = -ceiling_distance_m;
  r.room = std::move(room);
  return r;
}

}  // namespace pagc::cli
