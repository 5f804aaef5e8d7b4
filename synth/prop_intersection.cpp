#include "synth/prop_intersection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pagc::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smaller root of a·t² + 2b·t + c = 0 that exceeds t_min (+∞ if none): a > 0.
double entry_root(double a, double b, double c, double t_min) {
  const double disc = b * b - a * c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a;
  return t0 > t_min ? t0 : kInf;  // the far root means the origin is inside: not an entry
}

double cylinder_entry(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      Eigen::Vector3d* normal) {
  const double cx = 0.5 * (b.lo.x() + b.hi.x()), cz = 0.5 * (b.lo.z() + b.hi.z());
  const double r = 0.5 * (b.hi.x() - b.lo.x());
  const double ox = o.x() - cx, oz = o.z() - cz;
  double best = kInf;
  const double a = d.x() * d.x() + d.z() * d.z();
  if (a > 0.0) {
    const double t = entry_root(a, ox * d.x() + oz * d.z(), ox * ox + oz * oz - r * r, t_min);
    const double y = o.y() + t * d.y();
    if (t < best && y >= b.lo.y() && y <= b.hi.y()) {
      best = t;
      *normal = Eigen::Vector3d(ox + t * d.x(), 0.0, oz + t * d.z()) / r;
    }
  }
  if (d.y() != 0.0) {
    const double yc = d.y() > 0.0 ? b.lo.y() : b.hi.y();  // the cap facing the origin
    const double t = (yc - o.y()) / d.y();
    const double px = ox + t * d.x(), pz = oz + t * d.z();
    if (t > t_min && t < best && px * px + pz * pz <= r * r) {
      best = t;
      *normal = Eigen::Vector3d(0.0, d.y() > 0.0 ? -1.0 : 1.0, 0.0);
    }
  }
  return best;
}

double ellipsoid_entry(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                       Eigen::Vector3d* normal) {
  const Eigen::Vector3d c = 0.5 * (b.lo + b.hi), r = 0.5 * (b.hi - b.lo);
  const Eigen::Vector3d os = (o - c).cwiseQuotient(r), ds = d.cwiseQuotient(r);
  const double t = entry_root(ds.squaredNorm(), os.dot(ds), os.squaredNorm() - 1.0, t_min);
  if (t == kInf) return kInf;
  *normal = (o + t * d - c).cwiseQuotient(r.cwiseProduct(r)).normalized();
  return t;
}

}  // namespace

double box_entry_from(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      Eigen::Vector3d* normal) {
  double t_near = -kInf, t_far = kInf;
  int ax = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return kInf;
      continue;
    }
    double t0 = (b.lo[i] - o[i]) / d[i], t1 = (b.hi[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) { t_near = t0; ax = i; }
    if (t1 < t_far) t_far = t1;
  }
  if (!(t_near <= t_far) || !(t_near > t_min)) return kInf;
  *normal = Eigen::Vector3d::Zero();
  (*normal)[ax] = d[ax] > 0.0 ? -1.0 : 1.0;
  return t_near;
}

double prop_entry(const Prop& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                  Eigen::Vector3d* normal) {
  switch (p.shape) {
    case PropShape::Box: return box_entry_from(p.box, o, d, t_min, normal);
    case PropShape::Cylinder: return cylinder_entry(p.box, o, d, t_min, normal);
    case PropShape::Ellipsoid: return ellipsoid_entry(p.box, o, d, t_min, normal);
  }
  return kInf;
}

bool ray_meets_box(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) {
  double t_near = 0.0, t_far = t_max;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return false;
      continue;
    }
    double t0 = (b.lo[i] - o[i]) / d[i], t1 = (b.hi[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far;
}

double first_prop_entry(const std::vector<Prop>& props, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        double t_min, double t_max, int* index, Eigen::Vector3d* normal) {
  double best = t_max;
  *index = -1;
  for (size_t i = 0; i < props.size(); ++i) {
    const Prop& p = props[i];
    if (p.group_end > 0 && !ray_meets_box(p.group_box, o, d, best)) {
      i = static_cast<size_t>(p.group_end) - 1;
      continue;
    }
    Eigen::Vector3d n;
    const double t = prop_entry(p, o, d, t_min, &n);
    if (t < best) {
      best = t;
      *index = static_cast<int>(i);
      *normal = n;
    }
  }
  return best;
}

double box_distance(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv,
                    double t_min) {
  double t_near = -kInf, t_far = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return kInf;
      continue;
    }
    double t0 = (b.lo[i] - o[i]) * inv[i], t1 = (b.hi[i] - o[i]) * inv[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far && t_near > t_min ? t_near : kInf;
}

double first_prop_distance(const std::vector<Prop>& props, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& inv, double t_min, double t_max) {
  double best = t_max;
  for (size_t i = 0; i < props.size(); ++i) {
    const Prop& p = props[i];
    // the bounding box first: it is the box itself, or holds the cylinder, ellipsoid or group
    const AxisBox& bound = p.group_end > 0 ? p.group_box : p.box;
    const double tb = p.group_end > 0 ? (ray_meets_box(bound, o, d, best) ? 0.0 : kInf) : box_distance(bound, o, d, inv, t_min);
    if (!(tb < best)) {
      if (p.group_end > 0) i = static_cast<size_t>(p.group_end) - 1;
      continue;
    }
    if (p.shape == PropShape::Box) {
      if (p.group_end <= 0) best = tb;
      else best = std::min(best, box_distance(p.box, o, d, inv, t_min));
      continue;
    }
    Eigen::Vector3d n;
    best = std::min(best, prop_entry(p, o, d, t_min, &n));
  }
  return best;
}

}  // namespace pagc::synth
