#include "panorama/geometry/room_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "panorama/geometry/polygon_intersection.h"

namespace pagc::geometry {

namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double ray_angle(const Vec3& p, const Vec3& q) { return std::atan2(p.cross(q).norm(), p.dot(q)); }

bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double eps) {
  return cross2(b - a, p - a) >= -eps && cross2(c - b, p - b) >= -eps && cross2(a - c, p - c) >= -eps;
}

// Vertices merged by position (to a micrometre), so pieces computed from either side of a shared
// edge become one vertex; texture coordinates are per face corner.
class MeshBuilder {
 public:
  void face(Vec3 a, Vec3 b, Vec3 c, const Vec3& inward) {
    // Rounding leaves points meant to be on the seam plane at |x| ~ 1e-16: put them on it, so
    // the seam test and the u they get do not depend on the sign of the rounding.
    for (Vec3* v : {&a, &b, &c})
      if (std::abs(v->x()) < 1e-9) v->x() = 0.0;
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-18) return;  // degenerate (collinear polygon vertices)
    if (n.dot(inward) < 0) std::swap(b, c);
    if (crosses_back_seam(a, b, c)) {
      const Vec3 tri[3] = {a, b, c};
      piece(clip(tri, -1), -1);
      piece(clip(tri, +1), +1);
    } else {
      piece({a, b, c}, 0);
    }
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  static bool on_back_seam(const Vec3& v) { return v.x() == 0.0 && v.z() < 0.0; }
  // Where the edge meets x = 0, computed in one order whichever face asks.
  static Vec3 seam_point(Vec3 p, Vec3 q) {
    if (std::lexicographical_compare(q.data(), q.data() + 3, p.data(), p.data() + 3)) std::swap(p, q);
    const double t = p.x() / (p.x() - q.x());
    Vec3 r = p + t * (q - p);
    r.x() = 0.0;
    return r;
  }
  static bool crosses_back_seam(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 v[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
      const Vec3 &p = v[i], &q = v[(i + 1) % 3];
      if (on_back_seam(p)) return true;
      if ((p.x() < 0 && q.x() > 0) || (p.x() > 0 && q.x() < 0))
        if (seam_point(p, q).z() < 0) return true;
    }
    return false;
  }
  // Sutherland–Hodgman against x ≤ 0 (side −1) or x ≥ 0 (side +1); order (winding) is kept.
  static std::vector<Vec3> clip(const Vec3 (&tri)[3], int side) {
    std::vector<Vec3> out;
    for (int i = 0; i < 3; ++i) {
      const Vec3 &p = tri[i], &q = tri[(i + 1) % 3];
      if (side * p.x() >= 0) out.push_back(p);
      if ((p.x() < 0 && q.x() > 0) || (p.x() > 0 && q.x() < 0)) out.push_back(seam_point(p, q));
    }
    return out;
  }
  int vertex(const Vec3& p) {
    const std::array<long long, 3> key = {std::llround(p.x() * 1e6), std::llround(p.y() * 1e6),
                                          std::llround(p.z() * 1e6)};
    const auto [it, added] = index_.try_emplace(key, static_cast<int>(mesh_.positions.size()));
    if (added) mesh_.positions.push_back(p.cast<float>());
    return it->second;
  }
  // Equal (u, v) pairs share one entry: the OBJ stays about as long as its vertex list.
  int texture_coordinate(float u, float v) {
    const auto [it, added] = uv_index_.try_emplace({u, v}, static_cast<int>(mesh_.uvs.size()));
    if (added) mesh_.uvs.emplace_back(u, v);
    return it->second;
  }
  // A convex piece on one side of the seam (0: not cut), fanned from its first vertex.
  void piece(const std::vector<Vec3>& poly, int side) {
    if (poly.size() < 3) return;
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      const Vec3 v[3] = {poly[0], poly[k], poly[k + 1]};
      if ((v[1] - v[0]).cross(v[2] - v[0]).norm() < 1e-18) continue;
      TriangleMesh::Face f;
      double u[3], t[3];
      bool pole[3];
      double u_sum = 0;
      int u_n = 0;
      for (int c = 0; c < 3; ++c) f.v[c] = vertex(v[c]);
      // A sliver whose corners merged (a seam cut within a micrometre of a vertex) is an edge.
      if (f.v[0] == f.v[1] || f.v[1] == f.v[2] || f.v[2] == f.v[0]) continue;
      for (int c = 0; c < 3; ++c) {
        pole[c] = v[c].x() == 0.0 && v[c].z() == 0.0;
        t[c] = 0.5 - std::asin(std::clamp(v[c].y() / v[c].norm(), -1.0, 1.0)) / kPi;
        if (pole[c]) continue;
        u[c] = on_back_seam(v[c]) ? (side < 0 ? 0.0 : 1.0) : (std::atan2(v[c].x(), v[c].z()) + kPi) / (2 * kPi);
        u_sum += u[c];
        ++u_n;
      }
      for (int c = 0; c < 3; ++c) {
        if (pole[c]) {
          u[c] = u_n ? u_sum / u_n : 0.5;
          t[c] = v[c].y() > 0 ? 0.0 : 1.0;
        }
        f.t[c] = texture_coordinate(static_cast<float>(u[c]), static_cast<float>(t[c]));
      }
      mesh_.faces.push_back(f);
    }
  }

  TriangleMesh mesh_;
  std::map<std::array<long long, 3>, int> index_;
  std::map<std::pair<float, float>, int> uv_index_;
};

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon_indices(const FloorPlan& plan) {
  const int n = static_cast<int>(plan.size());
  if (n < 3) throw Error(ErrorKind::InvalidArgument, "room mesh: the floor plan has fewer than 3 corners");
  if (!is_simple_polygon(plan))
    throw Error(ErrorKind::InvalidArgument, "room mesh: the floor plan is not a simple polygon (edges cross or fold)");
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  if (signed_area(plan) < 0) std::reverse(v.begin(), v.end());
  double scale = 0;
  for (const auto& p : plan) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double eps = 1e-12 * std::max(scale * scale, 1e-300);
  std::vector<std::array<int, 3>> tris;
  while (v.size() > 3) {
    bool clipped = false;
    // Pass 0: strictly convex ears with no other vertex inside; pass 1 also clips a collinear
    // vertex (a zero-area triangle) so a polygon with a straight-through corner still closes.
    for (int pass = 0; pass < 2 && !clipped; ++pass) {
      const int m = static_cast<int>(v.size());
      for (int i = 0; i < m && !clipped; ++i) {
        const int a = v[(i + m - 1) % m], b = v[i], c = v[(i + 1) % m];
        const double turn = cross2(plan[b] - plan[a], plan[c] - plan[b]);
        if (pass == 0 ? turn <= eps : std::abs(turn) > eps) continue;
        bool empty = true;
        for (int k = 0; k < m && empty; ++k) {
          const int p = v[k];
          if (p == a || p == b || p == c) continue;
          if (pass == 0 && in_triangle(plan[p], plan[a], plan[b], plan[c], eps)) empty = false;
        }
        if (!empty) continue;
        tris.push_back({a, b, c});
        v.erase(v.begin() + i);
        clipped = true;
      }
    }
    if (!clipped)
      throw Error(ErrorKind::InvalidArgument, "room mesh: the floor plan is not a simple polygon (no ear to clip)");
  }
  tris.push_back({v[0], v[1], v[2]});
  return tris;
}

TriangleMesh build_room_mesh(const FloorPlan& plan, double h_c, double h_u, const RoomMeshOptions& o) {
  for (const auto& p : plan)
    if (!p.allFinite()) throw Error(ErrorKind::InvalidArgument, "room mesh: a floor-plan corner is not finite");
  if (!(std::isfinite(h_c) && h_c > 0 && std::isfinite(h_u) && h_u > 0))
    throw Error(ErrorKind::InvalidArgument, "room mesh: camera height and ceiling distance must be finite and > 0");
  if (!(o.max_angle_deg > 0 && std::isfinite(o.max_angle_deg)))
    throw Error(ErrorKind::InvalidArgument, "room mesh: max_angle_deg must be finite and > 0");
  const int np = static_cast<int>(plan.size());
  std::vector<std::array<int, 3>> tris = triangulate_polygon_indices(plan);
  FloorPlan pts = plan;
  // The camera's foot point as a vertex (it becomes the nadir / zenith of floor / ceiling).
  for (size_t k = 0; k < tris.size(); ++k) {
    const auto [a, b, c] = tris[k];
    const Vec2 o2 = Vec2::Zero();
    const double area = cross2(pts[b] - pts[a], pts[c] - pts[a]);
    const double wa = cross2(pts[b] - o2, pts[c] - o2) / area, wb = cross2(pts[c] - o2, pts[a] - o2) / area,
                 wc = 1.0 - wa - wb;
    if (area > 0 && wa > 1e-9 && wb > 1e-9 && wc > 1e-9) {
      const int s = static_cast<int>(pts.size());
      pts.push_back(o2);
      tris[k] = {a, b, s};
      tris.push_back({b, c, s});
      tris.push_back({c, a, s});
      break;
    }
  }
  // Subdivision counts from the largest angle any original edge subtends.
  const double max_angle = o.max_angle_deg * kPi / 180.0;
  const auto at = [&](int i, double y) { return Vec3(pts[i].x(), y, pts[i].y()); };
  double worst_h = 0, worst_v = 0;
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e)
      for (double y : {h_c, -h_u, 0.0}) worst_h = std::max(worst_h, ray_angle(at(t[e], y), at(t[(e + 1) % 3], y)));
  for (int k = 0; k < np; ++k) {
    const Vec2 &a = plan[k], &b = plan[(k + 1) % np];
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    const double s = len2 > 0 ? std::clamp(-a.dot(d) / len2, 0.0, 1.0) : 0.0;
    const double rho = (a + s * d).norm();
    worst_v = std::max(worst_v, std::atan2(h_c, rho) + std::atan2(h_u, rho));
  }
  const int kMaxPieces = 96;  // bounds the file (and the time) for a camera close to a wall
  const int n = std::clamp(static_cast<int>(std::ceil(worst_h / max_angle)), 1, kMaxPieces);
  const int m = std::clamp(static_cast<int>(std::ceil(worst_v / max_angle)), 1, kMaxPieces);

  // Point i/n of the way along edge ia → ib, computed in one order whichever surface asks.
  const auto edge_point = [&](int ia, int ib, int i) -> Vec2 {
    if (ia > ib) {
      std::swap(ia, ib);
      i = n - i;
    }
    if (i == 0) return pts[ia];
    if (i == n) return pts[ib];
    return pts[ia] + (pts[ib] - pts[ia]) * (static_cast<double>(i) / n);
  };
  MeshBuilder mb;
  for (const auto& t : tris) {
    // Plain variables, not a structured binding: C++17 lambdas cannot capture bindings (clang).
    const int ia = t[0], ib = t[1], ic = t[2];
    // Barycentric grid q(i, j) = A + i/n (B − A) + j/n (C − A), edges through edge_point.
    const auto q = [&](int i, int j) -> Vec2 {
      if (j == 0) return edge_point(ia, ib, i);
      if (i == 0) return edge_point(ia, ic, j);
      if (i + j == n) return edge_point(ib, ic, j);
      return pts[ia] + (pts[ib] - pts[ia]) * (static_cast<double>(i) / n) +
             (pts[ic] - pts[ia]) * (static_cast<double>(j) / n);
    };
    for (const auto& side : {std::pair<double, Vec3>{h_c, Vec3(0, -1, 0)}, {-h_u, Vec3(0, 1, 0)}}) {
      const double y = side.first;
      const Vec3& inward = side.second;
      const auto P = [&](const Vec2& p) { return Vec3(p.x(), y, p.y()); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j) {
          mb.face(P(q(i, j)), P(q(i + 1, j)), P(q(i, j + 1)), inward);
          if (i + j + 1 < n) mb.face(P(q(i + 1, j)), P(q(i + 1, j + 1)), P(q(i, j + 1)), inward);
        }
    }
  }
  const double orientation = signed_area(plan) > 0 ? 1.0 : -1.0;
  for (int k = 0; k < np; ++k) {
    const int ia = k, ib = (k + 1) % np;
    const Vec2 d = plan[ib] - plan[ia];
    const Vec3 inward = orientation * Vec3(-d.y(), 0.0, d.x());  // left of the edge in (x, z) for CCW
    const auto W = [&](int i, int j) {
      const Vec2 p = edge_point(ia, ib, i);
      const double y = j == 0 ? -h_u : j == m ? h_c : -h_u + (h_c + h_u) * (static_cast<double>(j) / m);
      return Vec3(p.x(), y, p.y());
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        mb.face(W(i, j), W(i + 1, j), W(i, j + 1), inward);
        mb.face(W(i + 1, j), W(i + 1, j + 1), W(i, j + 1), inward);
      }
  }
  return mb.take();
}

}  // namespace pagc::geometry
