#include "synth/area_light.h"

#include <Eigen/Geometry>
#include <cmath>

#include "panorama/geometry/conventions.h"

namespace pagc::synth {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr int kDiscSides = 12;
constexpr int kMaxVertices = 2 * kDiscSides;

int light_polygon(const AreaLight& l, Vec3* v) {
  if (l.shape == LightShape::Rectangle) {
    v[0] = l.centre - l.half_u - l.half_v;
    v[1] = l.centre + l.half_u - l.half_v;
    v[2] = l.centre + l.half_u + l.half_v;
    v[3] = l.centre - l.half_u + l.half_v;
    return 4;
  }
  // 12-gon of the disc's area: area (n/2)·sin(2π/n)·r² = 3r², so the radius grows by √(π/3).
  const double grow = std::sqrt(geometry::kPi / 3.0);
  for (int i = 0; i < kDiscSides; ++i) {
    const double a = 2.0 * geometry::kPi * i / kDiscSides;
    v[i] = l.centre + grow * (std::cos(a) * l.half_u + std::sin(a) * l.half_v);
  }
  return kDiscSides;
}

}  // namespace

double projected_solid_angle(const AreaLight& l, const Vec3& p, const Vec3& n) {
  const Vec3 to_p = p - l.centre;
  const double along = l.normal.dot(to_p);
  if (along <= 0.0) return 0.0;  // behind the emitter
  // Far from the light (8 times its half size) the point-source form A·cos·cos/r² is within
  // about 1 % of the exact value (no clipping there: a light that far cannot straddle the surface's
  // plane by more than its size, which the cosine clamp covers to that accuracy).
  const double r2 = to_p.squaredNorm(), size2 = l.half_u.squaredNorm() + l.half_v.squaredNorm();
  if (r2 > 64.0 * size2) {
    const double area = (l.shape == LightShape::Rectangle ? 4.0 : geometry::kPi) * l.half_u.norm() * l.half_v.norm();
    const double cos_s = std::max(0.0, -n.dot(to_p)) / std::sqrt(r2);
    return area * cos_s * (along / std::sqrt(r2)) / r2;
  }
  Vec3 in[kMaxVertices], out[kMaxVertices];
  const int count = light_polygon(l, in);
  // Clip to the half-space in front of the surface (Sutherland–Hodgman against one plane).
  constexpr double kEps = 1e-9;
  int m = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3 &a = in[i], &b = in[(i + 1) % count];
    const double da = n.dot(a - p) - kEps, db = n.dot(b - p) - kEps;
    if (da > 0.0) out[m++] = a;
    if ((da > 0.0) != (db > 0.0)) out[m++] = a + (da / (da - db)) * (b - a);
  }
  if (m < 3) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < m; ++i) {
    const Vec3 a = (out[i] - p).normalized(), b = (out[(i + 1) % m] - p).normalized();
    const Vec3 c = a.cross(b);
    const double s = c.norm();
    if (s <= 0.0) continue;
    sum += std::atan2(s, a.dot(b)) * n.dot(c / s);
  }
  return 0.5 * std::abs(sum);
}

Vec3 light_point(const AreaLight& l, double u, double v) {
  if (l.shape == LightShape::Rectangle) return l.centre + (2.0 * u - 1.0) * l.half_u + (2.0 * v - 1.0) * l.half_v;
  // Shirley–Chiu concentric map of the square onto the disc.
  const double a = 2.0 * u - 1.0, b = 2.0 * v - 1.0;
  double r, phi;
  if (a == 0.0 && b == 0.0) return l.centre;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (geometry::kPi / 4.0) * (b / a);
  } else {
    r = b;
    phi = geometry::kPi / 2.0 - (geometry::kPi / 4.0) * (a / b);
  }
  return l.centre + r * (std::cos(phi) * l.half_u + std::sin(phi) * l.half_v);
}

bool light_covers(const AreaLight& l, const Vec3& p) {
  return std::abs((p - l.centre).dot(l.normal)) <= 1e-6 && light_covers_loose(l, p);
}

bool light_covers_loose(const AreaLight& l, const Vec3& p) {
  const Vec3 q = p - l.centre;
  const double a = q.dot(l.half_u) / l.half_u.squaredNorm(), b = q.dot(l.half_v) / l.half_v.squaredNorm();
  if (l.shape == LightShape::Rectangle) return std::abs(a) <= 1.0 && std::abs(b) <= 1.0;
  return a * a + b * b <= 1.0;
}

}  // namespace pagc::synth
