#include "synth/realistic_shading.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "panorama/geometry/conventions.h"
#include "synth/area_light.h"
#include "synth/outdoor_view.h"
#include "synth/procedural_noise.h"
#include "synth/realistic_materials.h"
#include "synth/scene_occlusion.h"
#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kAoRadius = 0.6;     // metres
constexpr double kSurfaceOffset = 1e-4;

double luminance(const Vec3& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

// Orthonormal tangents of a unit normal.
void tangents(const Vec3& n, Vec3* t, Vec3* b) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  *t = n.cross(a).normalized();
  *b = n.cross(*t);
}

// The random numbers of one sample's rays: a SplitMix64 stream per (pixel, sample, purpose).
SplitMix64 sample_stream(const PixelSample& ps, uint64_t purpose) {
  return SplitMix64(mix64(ps.pixel_key ^ (0xD1B54A32D192ED03ULL * (purpose + 1))));
}

// cos and sin of the golden-angle azimuths j·2.39996 of the AO strata (j < 64).
struct GoldenAzimuths {
  double c[64], s[64];
  GoldenAzimuths() {
    for (int j = 0; j < 64; ++j) {
      c[j] = std::cos(2.399963229728653 * j);
      s[j] = std::sin(2.399963229728653 * j);
    }
  }
};

double ambient_occlusion(const SynthScene& s, const Vec3& p, const Vec3& n, const PixelSample& ps) {
  static const GoldenAzimuths golden;
  const int per = std::max(1, 8 / ps.count), total = per * ps.count;
  SplitMix64 pixel = sample_stream(ps, 0);  // shared by the pixel's samples: rotation of the strata
  const int rot = pixel.uniform_int(0, total - 1);
  const double spin = 2.0 * geometry::kPi * pixel.uniform();
  SplitMix64 r = sample_stream(ps, 1 + static_cast<uint64_t>(ps.index));
  Vec3 t, b;
  tangents(n, &t, &b);
  // Strata in cos²θ (equal cosine-weighted mass), azimuths a golden-angle sequence turned by `spin`.
  const double cs = std::cos(spin), sn = std::sin(spin);
  const Vec3 t2 = cs * t + sn * b, b2 = -sn * t + cs * b;
  double open = 0.0;
  for (int k = 0; k < per; ++k) {
    const int j = (ps.index * per + k + rot) % total;
    const double u1 = (j + r.uniform()) / total;
    const double rad = std::sqrt(u1);
    const Vec3 d = rad * golden.c[j % 64] * t2 + rad * golden.s[j % 64] * b2 + std::sqrt(std::max(0.0, 1.0 - u1)) * n;
    open += first_occluder(s, p, d, kSurfaceOffset, kAoRadius) / kAoRadius;
  }
  return open / per;
}

// Fraction of the light's stratified points (this sample's share of the pixel's) a shadow ray reaches.
double light_visibility(const SynthScene& s, const AreaLight& l, int light_index, const Vec3& p,
                        const PixelSample& ps) {
  // Windows are large and mostly hidden by vertical edges (curtains, jambs, the corners of the
  // room): twice the rays of a lamp, all strata along the window's width (v is jittered freely).
  const bool window = l.kind == LightKind::Window;
  const int per_pixel = window ? 8 : 4;
  const int per = std::max(1, per_pixel / ps.count), total = per * ps.count;
  int g = 1;
  while (g * g < total) ++g;
  if (window) g = total;
  const int gv = window ? 1 : (total % g == 0) ? total / g : g;
  const uint64_t purpose = 100 + 100 * static_cast<uint64_t>(light_index);
  const int rot = sample_stream(ps, purpose).uniform_int(0, total - 1);
  SplitMix64 r = sample_stream(ps, purpose + 1 + static_cast<uint64_t>(ps.index));
  int seen = 0;
  for (int k = 0; k < per; ++k) {
    const int j = (ps.index * per + k + rot) % total;
    const double u = (j % g + r.uniform()) / g;
    const double v = (j / g + r.uniform()) / gv;
    if (!segment_blocked(s, p, light_point(l, u, std::min(v, 1.0 - 1e-12)))) ++seen;
  }
  return static_cast<double>(seen) / per;
}

// Sunlight reaching p: the ray towards the sun must leave through a window's glass with nothing
// in between (a hard shadow: the sun is small).
double sun_visibility(const SynthScene& s, const Vec3& p) {
  const Vec3& d = s.look.to_sun;
  for (const Window& w : s.windows) {
    const Eigen::Vector2d a = s.plan[w.rect.edge], b = s.plan[(w.rect.edge + 1) % s.plan.size()];
    const Eigen::Vector2d u = (b - a).normalized(), inward(-u.y(), u.x());
    const double across = inward.x() * d.x() + inward.y() * d.z();  // < 0: the ray heads out
    if (across >= 0.0) continue;
    const double dist = inward.dot(Eigen::Vector2d(p.x(), p.z()) - a);
    if (dist <= 0.0) continue;  // p is not in front of this wall
    const double t = dist / -across;
    const Vec3 q = p + t * d;
    const double along = u.dot(Eigen::Vector2d(q.x(), q.z()) - a);
    const double f = w.frame_width;
    const double glass_top = w.rect.y_top + f, glass_bottom = w.rect.y_bottom - f;
    const double blinds = (glass_bottom - glass_top) * w.blind_drop;  // from the top
    if (along < w.rect.s0 + f || along > w.rect.s1 - f || q.y() < glass_top + blinds || q.y() > glass_bottom) continue;
    if (!segment_blocked(s, p, q)) return 1.0;
  }
  return 0.0;
}

// The lights seen in a polished surface: the mirror ray, blurred by a roughness that falls with
// the gloss, meets a light's face with nothing in between → its radiance (a window: the outdoors
// in that direction) × gloss × Schlick's Fresnel factor (strong at grazing angles, as on floors).
Vec3 mirrored_lights(const SynthScene& s, const Vec3& p, const Vec3& n, const Vec3& dir, double gloss,
                     const PixelSample& ps) {
  SplitMix64 r = sample_stream(ps, 50 + static_cast<uint64_t>(ps.index));
  Vec3 t, b;
  tangents(n, &t, &b);
  const double rough = 0.015 + 0.1 * (1.0 - gloss);
  const Vec3 m = dir - 2.0 * dir.dot(n) * n;
  const double jb = 2.0 * r.uniform() - 1.0;  // b's, then t's: see draw order in synth_rng.h
  const double jt = 2.0 * r.uniform() - 1.0;
  const Vec3 ray = (m + rough * (jt * t + jb * b)).normalized();
  if (ray.dot(n) <= 0.0) return Vec3::Zero();
  const AreaLight* seen = nullptr;
  double best = std::numeric_limits<double>::infinity();
  Vec3 q;
  for (const AreaLight& l : s.lights) {
    const double facing = ray.dot(l.normal);
    if (facing >= 0.0 || l.radiance.maxCoeff() <= 0.0) continue;  // its back, or a lamp that is off
    const double tl = (l.centre - p).dot(l.normal) / facing;
    if (!(tl > 0.0 && tl < best)) continue;
    const Vec3 hit = p + tl * ray;
    if (!light_covers_loose(l, hit)) continue;
    best = tl;
    seen = &l;
    q = hit;
  }
  if (!seen || segment_blocked(s, p, q)) return Vec3::Zero();
  const double c = std::max(0.0, -dir.dot(n));
  const double fresnel = 0.04 + 0.96 * std::pow(1.0 - c, 5.0);
  const Vec3 radiance = seen->kind == LightKind::Window
                            ? Vec3(outdoor_radiance(s, s.windows[seen->window], ray) *
                                   (1.0 - 0.75 * s.windows[seen->window].blind_drop))
                            : seen->radiance;
  return radiance * (gloss * fresnel);
}

}  // namespace

RealisticExposure realistic_exposure(const SynthScene& s) {
  RealisticExposure e;
  constexpr int kProbes = 96;
  Vec3 direct_sum = Vec3::Zero();
  std::vector<std::pair<Vec3, Vec3>> seen;  // albedo, direct irradiance
  for (int i = 0; i < kProbes; ++i) {
    // Fibonacci sphere: even directions, fixed for every scene.
    const double zc = 1.0 - (2.0 * i + 1.0) / kProbes;
    const double phi = std::asin(zc), theta = std::remainder(2.399963229728653 * i, 2.0 * geometry::kPi);
    const SceneHit hit = cast_scene_ray(s, theta, phi);
    const Vec3 dir = geometry::ray_direction(theta, phi);
    const SurfaceLook look = realistic_surface(s, hit, dir);
    if (!look.lit) continue;
    const Vec3 p = hit.t * dir + kSurfaceOffset * hit.normal;
    Vec3 direct = Vec3::Zero();
    for (const AreaLight& l : s.lights) direct += l.radiance * projected_solid_angle(l, p, hit.normal);
    direct_sum += direct;
    seen.emplace_back(look.albedo, direct);
  }
  if (seen.empty()) return e;
  const Vec3 mean_direct = direct_sum / static_cast<double>(seen.size());
  e.indirect = s.look.ambient * mean_direct;
  e.from_floor = 0.5 * s.materials.floor_albedo.cwiseProduct(mean_direct);
  double mean = 0.0;
  for (const auto& [albedo, direct] : seen)
    mean += luminance(albedo.cwiseProduct(direct + e.indirect + 0.5 * e.from_floor)) / geometry::kPi;
  mean /= static_cast<double>(seen.size());
  if (mean > 1e-12) e.exposure = 0.32 * s.look.exposure_bias / mean;
  return e;
}

Vec3 shade_realistic(const SynthScene& s, const RealisticExposure& ex, const SceneHit& hit, const Vec3& dir,
                     const PixelSample& ps) {
  const SurfaceLook look = realistic_surface(s, hit, dir);
  Vec3 c = look.emission;
  if (look.lit) {
    const Vec3& n = hit.normal;
    const Vec3 p = hit.t * dir + kSurfaceOffset * n;
    const Vec3 reflected = dir - 2.0 * dir.dot(n) * n;
    // Polished surfaces (gloss ≥ 0.3) mirror the lights; the less glossy get a highlight lobe.
    const bool mirror = look.gloss >= 0.3;
    const double ks = mirror ? 0.0 : 0.25 * look.gloss, m = 20.0 + 300.0 * look.gloss * look.gloss;
    Vec3 direct = Vec3::Zero(), highlight = Vec3::Zero();
    const int count = static_cast<int>(std::min<size_t>(s.lights.size(), PixelSolidAngles::kMaxLights));
    double omega[PixelSolidAngles::kMaxLights];
    PixelSolidAngles* cache = ps.cache;
    const bool flat = hit.source != HitSource::Prop || s.props[hit.index].shape == PropShape::Box;
    if (cache && cache->valid && flat && cache->source == hit.source && cache->index == hit.index &&
        cache->normal == n) {
      std::copy(cache->omega, cache->omega + count, omega);
    } else {
      for (int i = 0; i < count; ++i)
        omega[i] = s.lights[i].radiance.maxCoeff() > 0.0 ? projected_solid_angle(s.lights[i], p, n) : 0.0;
      if (cache && flat) {
        *cache = {true, hit.source, hit.index, n, {}};
        std::copy(omega, omega + count, cache->omega);
      }
    }
    double total = 0.0;
    for (int i = 0; i < count; ++i) total += omega[i] * luminance(s.lights[i].radiance);
    for (int i = 0; i < count; ++i) {
      const AreaLight& l = s.lights[i];
      if (omega[i] <= 0.0) continue;
      const bool minor = omega[i] * luminance(l.radiance) < 0.02 * total;
      const double vis = minor ? 1.0 : light_visibility(s, l, i, p, ps);
      if (vis <= 0.0) continue;
      direct += l.radiance * (omega[i] * vis);
      if (ks > 0.0) {
        const double rl = std::max(0.0, reflected.dot((l.centre - p).normalized()));
        const double lobe = std::min(1.0, (m + 2.0) / (2.0 * geometry::kPi) * std::pow(rl, m) * omega[i]);
        highlight += l.radiance * (ks * lobe * vis);
      }
    }
    if (s.look.sun_irradiance > 0.0) {
      const double cos_sun = n.dot(s.look.to_sun);
      if (cos_sun > 0.0 && hit.source != HitSource::Opening) {
        const double sun = sun_visibility(s, p);
        direct += s.look.sky_radiance * (s.look.sun_irradiance * cos_sun * sun);
      }
    }
    const double ao = hit.source == HitSource::Opening ? 0.6 : ambient_occlusion(s, p, n, ps);
    const Vec3 indirect = ex.indirect + ex.from_floor * (0.5 * (1.0 + n.y()));  // y down: n.y = 1 faces down
    if (mirror) highlight += mirrored_lights(s, p, n, dir, look.gloss, ps);
    c += look.albedo.cwiseProduct(direct + indirect * ao) / geometry::kPi + highlight;
  }
  return c * ex.exposure;
}

}  // namespace pagc::synth
