#include "synth/scene_ray_cast.h"

#include <cmath>
#include <limits>

#include "panorama/geometry/conventions.h"
#include "panorama/geometry/room_polygon.h"
#include "synth/prop_intersection.h"

namespace pagc::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Entry distance of the ray (origin 0, direction d, inverse inv) into the box and the entry axis;
// +∞ when it misses or the box is behind.
double box_entry(const AxisBox& b, const Eigen::Vector3d& inv, int* axis) {
  double t_near = -kInf, t_far = kInf;
  int ax = 0;
  for (int i = 0; i < 3; ++i) {
    double t0 = b.lo[i] * inv[i], t1 = b.hi[i] * inv[i];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) { t_near = t0; ax = i; }
    if (t1 < t_far) t_far = t1;
  }
  if (!(t_near <= t_far) || !(t_near > 0.0)) return kInf;
  *axis = ax;
  return t_near;
}

// Exit distance from a box the ray is inside of, and the exit axis.
double box_exit(const AxisBox& b, const Eigen::Vector3d& d, int* axis) {
  double t_far = kInf;
  int ax = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    const double t = (d[i] > 0.0 ? b.hi[i] : b.lo[i]) / d[i];
    if (t < t_far) { t_far = t; ax = i; }
  }
  *axis = ax;
  return t_far;
}

Eigen::Vector3d facing_normal(int axis, const Eigen::Vector3d& d) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
  return n;
}

}  // namespace

SceneHit cast_scene_ray(const SynthScene& s, double theta, double phi) {
  const double sp = std::sin(phi), cp = std::cos(phi);
  const Eigen::Vector3d d = geometry::ray_direction(theta, phi);
  const double h_c = s.camera_height, h_u = s.ceiling_distance();

  SceneHit hit;
  const geometry::WallHit wall = geometry::first_wall_hit(s.plan, theta);
  hit.t = wall.t / cp;
  hit.index = wall.edge;
  hit.cls = SurfaceClass::Wall;
  const double t_flr = sp > 0.0 ? h_c / sp : kInf;
  const double t_ceil = sp < 0.0 ? h_u / (-sp) : kInf;
  if (t_flr < hit.t) { hit.t = t_flr; hit.cls = SurfaceClass::Floor; hit.index = -1; }
  if (t_ceil < hit.t) { hit.t = t_ceil; hit.cls = SurfaceClass::Ceiling; hit.index = -1; }

  if (hit.cls == SurfaceClass::Wall && wall.edge >= 0) {
    const size_t n = s.plan.size();
    const Eigen::Vector2d a = s.plan[wall.edge];
    const Eigen::Vector2d e = s.plan[(wall.edge + 1) % n] - a;
    const double len = e.norm();
    const Eigen::Vector2d u = e / len;
    hit.normal = Eigen::Vector3d(-u.y(), 0.0, u.x());  // left of a CCW edge: into the room
    const Eigen::Vector3d p = hit.t * d;
    const double along = (Eigen::Vector2d(p.x(), p.z()) - a).dot(u);
    for (size_t i = 0; i < s.openings.size(); ++i) {
      const WallOpening& o = s.openings[i];
      if (o.edge != wall.edge || along < o.s0 || along > o.s1 || p.y() < o.y_top || p.y() > o.y_bottom) continue;
      int axis = 0;
      const double t_exit = std::max(box_exit(o.volume, d, &axis), hit.t);
      hit.t = t_exit;
      hit.source = HitSource::Opening;
      hit.index = static_cast<int>(i);
      hit.normal = facing_normal(axis, d);
      if (axis != 1) hit.cls = SurfaceClass::Wall;
      else if (d.y() > 0.0) hit.cls = o.volume.hi.y() == h_c ? SurfaceClass::Floor : SurfaceClass::Wall;
      else
        hit.cls = o.kind == OpeningKind::Doorway || o.kind == OpeningKind::Passage || o.volume.lo.y() == -h_u
                      ? SurfaceClass::Ceiling
                      : SurfaceClass::Wall;
      break;
    }
  } else {
    hit.normal = Eigen::Vector3d(0.0, hit.cls == SurfaceClass::Floor ? -1.0 : 1.0, 0.0);
  }

  const Eigen::Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  for (size_t i = 0; i < s.structures.size(); ++i) {
    int axis = 0;
    const double t = box_entry(s.structures[i].box, inv, &axis);
    if (t < hit.t) {
      hit.t = t;
      hit.source = HitSource::Structure;
      hit.index = static_cast<int>(i);
      hit.cls = s.structures[i].kind == StructureKind::Beam ? SurfaceClass::Ceiling : SurfaceClass::Wall;
      hit.normal = facing_normal(axis, d);
    }
  }
  for (size_t i = 0; i < s.furniture.size(); ++i) {
    int axis = 0;
    double t = box_entry(s.furniture[i].box, inv, &axis);
    if (t < hit.t && s.furniture[i].on_legs) {  // inside the bounds: the nearest of the parts
      AxisBox parts[5];
      const int n = furniture_parts(s.furniture[i], parts);
      t = kInf;
      for (int k = 0; k < n; ++k) {
        int a = 0;
        const double tk = box_entry(parts[k], inv, &a);
        if (tk < t) { t = tk; axis = a; }
      }
    }
    if (t < hit.t) {
      hit.t = t;
      hit.source = HitSource::Furniture;
      hit.index = static_cast<int>(i);
      hit.cls = SurfaceClass::Object;
      hit.normal = facing_normal(axis, d);
    }
  }
  if (!s.props.empty()) {
    int index = -1;
    Eigen::Vector3d n;
    const double t = first_prop_entry(s.props, Eigen::Vector3d::Zero(), d, 0.0, hit.t, &index, &n);
    if (index >= 0) {
      hit.t = t;
      hit.source = HitSource::Prop;
      hit.index = index;
      hit.cls = SurfaceClass::Object;
      hit.normal = n;
    }
  }
  return hit;
}

}  // namespace pagc::synth
