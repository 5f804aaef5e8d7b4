#include "synth/manhattan_plan.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "panorama/geometry/polygon_intersection.h"

namespace pagc::synth {

using geometry::FloorPlan;

geometry::FloorPlan make_manhattan_plan(double width, double depth, const std::array<CornerNotch, 4>& corners,
                                        const std::array<EdgeNotch, 4>& sides) {
  if (!(width > 0.0) || !(depth > 0.0))
    throw Error(ErrorKind::InvalidArgument, "make_manhattan_plan: width and depth must be > 0");
  const std::array<Eigen::Vector2d, 4> v = {Eigen::Vector2d(0, 0), Eigen::Vector2d(width, 0),
                                            Eigen::Vector2d(width, depth), Eigen::Vector2d(0, depth)};
  FloorPlan p;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& here = v[k];
    const Eigen::Vector2d to_prev = (v[(k + 3) % 4] - here).normalized();
    const Eigen::Vector2d to_next = (v[(k + 1) % 4] - here).normalized();
    const CornerNotch& c = corners[k];
    if (c.on) {
      // extents along the incoming and outgoing sides (X or Z, whichever they run along)
      const double a_prev = std::abs(to_prev.x()) > 0.5 ? c.along_x : c.along_z;
      const double a_next = std::abs(to_next.x()) > 0.5 ? c.along_x : c.along_z;
      p.push_back(here + a_prev * to_prev);
      p.push_back(here + a_prev * to_prev + a_next * to_next);
      p.push_back(here + a_next * to_next);
    } else {
      p.push_back(here);
    }
    const EdgeNotch& s = sides[k];
    if (s.on) {
      const Eigen::Vector2d inward(-to_next.y(), to_next.x());  // left of the edge: the room
      p.push_back(here + s.start * to_next);
      p.push_back(here + s.start * to_next + s.depth * inward);
      p.push_back(here + s.end * to_next + s.depth * inward);
      p.push_back(here + s.end * to_next);
    }
  }
  if (!is_manhattan(p) || !geometry::is_simple_polygon(p) || !(geometry::signed_area(p) > 0.0))
    throw Error(ErrorKind::InvalidArgument,
                "make_manhattan_plan: the notches overlap (the plan is not a simple Manhattan polygon)");
  return p;
}

bool is_manhattan(const FloorPlan& plan) {
  const size_t n = plan.size();
  if (n < 4 || n % 2) return false;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d e = plan[(k + 1) % n] - plan[k];
    const Eigen::Vector2d f = plan[(k + 2) % n] - plan[(k + 1) % n];
    const bool ex = e.y() == 0.0 && e.x() != 0.0, ez = e.x() == 0.0 && e.y() != 0.0;
    const bool fx = f.y() == 0.0 && f.x() != 0.0, fz = f.x() == 0.0 && f.y() != 0.0;
    if (!(ex || ez) || !(fx || fz) || ex == fx) return false;
  }
  return true;
}

namespace {

// Does segment a→b pass through the open interior of [lo, hi]? Liang–Barsky clip to the closed
// rectangle; the clipped piece enters the open interior iff its midpoint is strictly inside
// (a segment along the rectangle's boundary only touches it).
bool segment_enters_rect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                         const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int ax = 0; ax < 2; ++ax) {
    if (d[ax] == 0.0) {
      if (a[ax] < lo[ax] || a[ax] > hi[ax]) return false;
      continue;
    }
    double ta = (lo[ax] - a[ax]) / d[ax], tb = (hi[ax] - a[ax]) / d[ax];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d m = a + 0.5 * (t0 + t1) * d;
  const double eps = 1e-9;
  return m.x() > lo.x() + eps && m.x() < hi.x() - eps && m.y() > lo.y() + eps && m.y() < hi.y() - eps;
}

bool any_edge_enters(const FloorPlan& plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const size_t n = plan.size();
  for (size_t k = 0; k < n; ++k)
    if (segment_enters_rect(plan[k], plan[(k + 1) % n], lo, hi)) return true;
  return false;
}

}  // namespace

// With no edge through the open interior, the interior lies wholly inside or wholly outside the
// polygon, so its centre decides.
bool rect_inside_plan(const FloorPlan& plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return !any_edge_enters(plan, lo, hi) && geometry::contains_point(plan, 0.5 * (lo + hi));
}

bool rect_outside_plan(const FloorPlan& plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return !any_edge_enters(plan, lo, hi) && !geometry::contains_point(plan, 0.5 * (lo + hi));
}

bool rects_overlap(const Eigen::Vector2d& lo0, const Eigen::Vector2d& hi0, const Eigen::Vector2d& lo1,
                   const Eigen::Vector2d& hi1) {
  return lo0.x() < hi1.x() && lo1.x() < hi0.x() && lo0.y() < hi1.y() && lo1.y() < hi0.y();
}

double distance_to_boundary(const FloorPlan& plan, const Eigen::Vector2d& p) {
  double best = INFINITY;
  const size_t n = plan.size();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = plan[k], e = plan[(k + 1) % n] - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * e - p).norm());
  }
  return best;
}

double distance_to_rect(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dz = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::hypot(dx, dz);
}

}  // namespace pagc::synth
