#include "panorama/result_layout.h"

namespace pagc {
namespace {

RoomCorners to_public(const geometry::CornerLayout& c) {
  RoomCorners out;
  out.width = c.width;
  out.height = c.height;
  out.corners.reserve(c.corners.size());
  for (const geometry::LayoutCorner& k : c.corners) out.corners.push_back({k.x, k.y_ceil, k.y_floor});
  return out;
}

std::vector<FloorPlanPoint> to_public(const geometry::FloorPlan& plan) {
  std::vector<FloorPlanPoint> out;
  out.reserve(plan.size());
  for (const Eigen::Vector2d& p : plan) out.push_back({p.x(), p.y()});
  return out;
}

}  // namespace

DecodedLayout to_public(const geometry::LayoutDecodeResult& d) {
  DecodedLayout out;
  out.valid = d.valid;
  out.cuboid = d.cuboid;
  out.note = d.note;
  out.ratio = {d.ratio.z0, d.ratio.z1, d.ratio.kappa};
  out.peaks = d.peaks;
  out.walls.reserve(d.walls.size());
  for (const geometry::ManhattanWall& w : d.walls) out.walls.push_back({w.type, w.value, w.score, w.group});
  out.yaw = d.yaw;
  out.corners = to_public(d.corners);
  out.plan_pp = to_public(d.plan_pp);
  out.plan_unit = to_public(d.plan_unit);
  return out;
}

geometry::CornerLayout to_geometry(const RoomCorners& c) {
  geometry::CornerLayout out;
  out.width = c.width;
  out.height = c.height;
  out.corners.reserve(c.corners.size());
  for (const RoomCorner& k : c.corners) out.corners.push_back({k.x, k.y_ceil, k.y_floor});
  return out;
}

geometry::FloorPlan to_geometry(const std::vector<FloorPlanPoint>& plan) {
  geometry::FloorPlan out;
  out.reserve(plan.size());
  for (const FloorPlanPoint& p : plan) out.emplace_back(p[0], p[1]);
  return out;
}

LayoutResult layout_channels(const std::vector<float>& layout, int W) {
  LayoutResult l;
  l.corner_logit.assign(layout.begin(), layout.begin() + W);
  l.phi_ceil.assign(layout.begin() + W, layout.begin() + 2 * W);
  l.phi_floor.assign(layout.begin() + 2 * W, layout.begin() + 3 * W);
  return l;
}

geometry::LayoutDecodeResult to_geometry(const DecodedLayout& d) {
  geometry::LayoutDecodeResult out;
  out.valid = d.valid;
  out.cuboid = d.cuboid;
  out.note = d.note;
  out.ratio.z0 = d.ratio.z0;
  out.ratio.z1 = d.ratio.z1;
  out.ratio.kappa = d.ratio.kappa;
  out.peaks = d.peaks;
  out.walls.reserve(d.walls.size());
  for (const LayoutWall& w : d.walls) out.walls.push_back({w.type, w.value, w.score, w.group});
  out.yaw = d.yaw;
  out.corners = to_geometry(d.corners);
  out.plan_pp = to_geometry(d.plan_pp);
  out.plan_unit = to_geometry(d.plan_unit);
  return out;
}

}  // namespace pagc
