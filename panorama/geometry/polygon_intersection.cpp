#include "panorama/geometry/polygon_intersection.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace pagc::geometry {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross(b - a, c - a);
}

double scale_of(const Polygon2& p) {
  double s = 0.0;
  for (const auto& v : p) s = std::max(s, v.cwiseAbs().maxCoeff());
  return std::max(s, 1e-300);
}

bool on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p,
                double eps) {
  return std::abs(orient(a, b, p)) <= eps && std::min(a.x(), b.x()) - eps <= p.x() &&
         p.x() <= std::max(a.x(), b.x()) + eps && std::min(a.y(), b.y()) - eps <= p.y() &&
         p.y() <= std::max(a.y(), b.y()) + eps;
}

bool segments_touch(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d, double eps) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) &&
      ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps)))
    return true;
  return on_segment(a, b, c, eps) || on_segment(a, b, d, eps) || on_segment(c, d, a, eps) ||
         on_segment(c, d, b, eps);
}

// Drops repeated and collinear vertices, and orients counter-clockwise.
Polygon2 cleaned_ccw(const Polygon2& in) {
  const double eps = 1e-14 * scale_of(in) * scale_of(in);
  Polygon2 p;
  for (const auto& v : in)
    if (p.empty() || (v - p.back()).norm() > 1e-14 * scale_of(in)) p.push_back(v);
  while (p.size() > 1 && (p.front() - p.back()).norm() <= 1e-14 * scale_of(in)) p.pop_back();
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    for (size_t i = 0; i < p.size() && p.size() >= 3; ++i) {
      const size_t n = p.size();
      if (std::abs(orient(p[(i + n - 1) % n], p[i], p[(i + 1) % n])) <= eps) {
        p.erase(p.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
  }
  if (polygon_signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  return p;
}

bool point_in_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b, const Eigen::Vector2d& c, double eps) {
  return orient(a, b, p) >= -eps && orient(b, c, p) >= -eps && orient(c, a, p) >= -eps;
}

}  // namespace

double polygon_signed_area(const Polygon2& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

double polygon_area(const Polygon2& p) { return std::abs(polygon_signed_area(p)); }

bool is_simple_polygon(const Polygon2& p) {
  const size_t n = p.size();
  if (n < 3) return false;
  const double s = scale_of(p);
  const double eps = 1e-12 * s * s;
  for (size_t i = 0; i < n; ++i)
    if ((p[i] - p[(i + 1) % n]).norm() <= 1e-12 * s) return false;
  if (std::abs(polygon_signed_area(p)) <= eps) return false;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % n];
    // adjacent edge i+1 must not fold back onto edge i
    const Eigen::Vector2d& c = p[(i + 2) % n];
    if (std::abs(orient(a, b, c)) <= eps && (c - b).dot(a - b) > 0.0) return false;
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      if (segments_touch(a, b, p[j], p[(j + 1) % n], eps)) return false;
    }
  }
  return true;
}

std::vector<Triangle2> triangulate_polygon(const Polygon2& input) {
  Polygon2 p = cleaned_ccw(input);
  std::vector<Triangle2> tris;
  if (p.size() < 3) return tris;
  const double s = scale_of(p);
  const double eps = 1e-13 * s * s;
  while (p.size() > 3) {
    const size_t n = p.size();
    size_t ear = n;
    double best_fallback = -1.0;
    size_t fallback = 0;
    for (size_t i = 0; i < n && ear == n; ++i) {
      const Eigen::Vector2d &a = p[(i + n - 1) % n], &b = p[i], &c = p[(i + 1) % n];
      const double o = orient(a, b, c);
      if (o <= eps) continue;  // reflex or flat
      if (o > best_fallback) { best_fallback = o; fallback = i; }
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        if (k == i || k == (i + n - 1) % n || k == (i + 1) % n) continue;
        const Eigen::Vector2d& q = p[k];
        if ((q - a).norm() <= 1e-12 * s || (q - b).norm() <= 1e-12 * s ||
            (q - c).norm() <= 1e-12 * s)
          continue;
        if (point_in_triangle(q, a, b, c, eps)) empty = false;
      }
      if (empty) ear = i;
    }
    if (ear == n) {
      if (best_fallback < 0.0)
        throw Error(ErrorKind::InvalidArgument, "triangulate_polygon: polygon is not simple");
      ear = fallback;  // numerically ambiguous: clip the most convex vertex
    }
    const size_t m = p.size();
    tris.push_back({p[(ear + m - 1) % m], p[ear], p[(ear + 1) % m]});
    p.erase(p.begin() + static_cast<long>(ear));
  }
  if (orient(p[0], p[1], p[2]) > 0.0) tris.push_back({p[0], p[1], p[2]});
  return tris;
}

double convex_intersection_area(const Polygon2& subject, const Polygon2& clip) {
  Polygon2 out = subject;
  const size_t m = clip.size();
  for (size_t e = 0; e < m && !out.empty(); ++e) {
    const Eigen::Vector2d &a = clip[e], &b = clip[(e + 1) % m];
    Polygon2 in;
    in.swap(out);
    for (size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector2d &p = in[i], &q = in[(i + 1) % in.size()];
      const double dp = orient(a, b, p), dq = orient(a, b, q);
      if (dp >= 0.0) out.push_back(p);
      if ((dp >= 0.0) != (dq >= 0.0)) {
        const double t = dp / (dp - dq);
        out.push_back(p + t * (q - p));
      }
    }
  }
  return out.size() < 3 ? 0.0 : std::max(0.0, polygon_signed_area(out));
}

double intersection_area(const Polygon2& a, const Polygon2& b) {
  if (!is_simple_polygon(a) || !is_simple_polygon(b))
    throw Error(ErrorKind::InvalidArgument, "intersection_area: both polygons must be simple");
  const auto ta = triangulate_polygon(a), tb = triangulate_polygon(b);
  double sum = 0.0;
  for (const auto& t : ta) {
    const Polygon2 pt(t.begin(), t.end());
    for (const auto& u : tb) sum += convex_intersection_area(pt, Polygon2(u.begin(), u.end()));
  }
  return sum;
}

}  // namespace pagc::geometry
