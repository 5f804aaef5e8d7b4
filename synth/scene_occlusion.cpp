#include "synth/scene_occlusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "synth/prop_intersection.h"

namespace pagc::synth {
namespace {

// Nearest crossing of a wall outside every opening, in (t_min, t_max); t_max if none. The plan's
// edges are exactly axis-aligned (synth_scene.h), so each is one coordinate plane.
double wall_crossing(const SynthScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& inv, double t_min, double t_max) {
  const size_t n = s.plan.size();
  double best = t_max;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = s.plan[k], b = s.plan[(k + 1) % n];
    const bool along_x = a.y() == b.y();  // (x_c, z_c) plan: y() is z_c
    const int axis = along_x ? 2 : 0, other = along_x ? 0 : 2;
    const double plane = along_x ? a.y() : a.x();
    if (d[axis] == 0.0) continue;
    const double t = (plane - o[axis]) * inv[axis];
    if (!(t > t_min && t < best)) continue;
    const double u = o[other] + t * d[other];
    const double ua = along_x ? a.x() : a.y(), ub = along_x ? b.x() : b.y();
    if (u < std::min(ua, ub) || u > std::max(ua, ub)) continue;
    const double along = std::abs(u - ua), y = o.y() + t * d.y();
    bool through_opening = false;
    for (const WallOpening& op : s.openings)
      if (op.edge == static_cast<int>(k) && along >= op.s0 && along <= op.s1 && y >= op.y_top && y <= op.y_bottom)
        through_opening = true;
    if (!through_opening) best = t;
  }
  return best;
}

double furniture_distance(const Furniture& f, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          const Eigen::Vector3d& inv, double t_min) {
  if (!f.on_legs) return box_distance(f.box, o, d, inv, t_min);
  if (!ray_meets_box(f.box, o, d, std::numeric_limits<double>::infinity())) return std::numeric_limits<double>::infinity();
  AxisBox parts[5];
  const int n = furniture_parts(f, parts);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) best = std::min(best, box_distance(parts[k], o, d, inv, t_min));
  return best;
}

}  // namespace

double first_occluder(const SynthScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      double t_max) {
  double best = t_max;
  const double h_c = s.camera_height, h_u = s.ceiling_distance();
  if (d.y() > 0.0) best = std::min(best, std::max(t_min, (h_c - o.y()) / d.y()));
  if (d.y() < 0.0) best = std::min(best, std::max(t_min, (-h_u - o.y()) / d.y()));
  const Eigen::Vector3d inv = d.cwiseInverse();
  best = wall_crossing(s, o, d, inv, t_min, best);
  for (const Structure& st : s.structures) best = std::min(best, box_distance(st.box, o, d, inv, t_min));
  for (const Furniture& f : s.furniture) best = std::min(best, furniture_distance(f, o, d, inv, t_min));
  return first_prop_distance(s.props, o, d, inv, t_min, best);
}

bool segment_blocked(const SynthScene& s, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d v = q - p;
  const double len = v.norm();
  constexpr double kMargin = 1e-4;  // metres: the surfaces the segment starts and ends on
  if (len <= 2 * kMargin) return false;
  const Eigen::Vector3d d = v / len;
  const double t_max = len - kMargin;
  const Eigen::Vector3d inv = d.cwiseInverse();
  for (const Furniture& f : s.furniture)
    if (furniture_distance(f, p, d, inv, kMargin) < t_max) return true;
  for (const Structure& st : s.structures)
    if (box_distance(st.box, p, d, inv, kMargin) < t_max) return true;
  if (first_prop_distance(s.props, p, d, inv, kMargin, t_max) < t_max) return true;
  return wall_crossing(s, p, d, inv, kMargin, t_max) < t_max;
}

}  // namespace pagc::synth
