#include "synth/surface_shading.h"

#include <algorithm>
#include <cmath>

#include "synth/procedural_noise.h"

namespace pagc::synth {

using Vec3 = Eigen::Vector3d;

Vec3 floor_albedo(const Materials& m, double x, double z, uint64_t seed) {
  switch (m.floor_style) {
    case FloorStyle::Wood: {
      const double u = m.planks_along_x ? x : z, v = m.planks_along_x ? z : x;
      const double rv = v / m.plank_width, row = std::floor(rv), fv = rv - row;
      const int64_t r = static_cast<int64_t>(row);
      const double off = lattice_hash(r, 0, 7, seed) * m.plank_length;
      const double ru = (u + off) / m.plank_length, col = std::floor(ru), fu = ru - col;
      const double tone = 0.8 + 0.35 * lattice_hash(r, static_cast<int64_t>(col), 11, seed);
      const double grain = 0.86 + 0.14 * fractal_noise(u * 1.5, rv * 5.0, row, seed + 3, 2);
      double k = tone * grain;
      if (fv < 0.04 || fv > 0.96 || fu < 0.004) k *= 0.55;
      return m.floor_albedo * k;
    }
    case FloorStyle::Tile: {
      const double tu = x / m.tile_size, tv = z / m.tile_size;
      const double iu = std::floor(tu), iv = std::floor(tv), fu = tu - iu, fv = tv - iv;
      const double g = 0.005 / m.tile_size;
      if (fu < g || fu > 1.0 - g || fv < g || fv > 1.0 - g) return m.grout_albedo;
      const double k = (0.92 + 0.12 * lattice_hash(static_cast<int64_t>(iu), static_cast<int64_t>(iv), 5, seed)) *
                       (0.96 + 0.04 * fractal_noise(x * 4.0, z * 4.0, 0.0, seed + 1, 2));
      return m.floor_albedo * k;
    }
    case FloorStyle::Carpet:
      return m.floor_albedo * (0.8 + 0.2 * fractal_noise(x * 30.0, z * 30.0, 0.0, seed + 5, 2));
  }
  return m.floor_albedo;
}

Vec3 surface_albedo(const SynthScene& s, const SceneHit& hit, const Vec3& dir) {
  const Materials& m = s.materials;
  const uint64_t seed = m.texture_seed;
  const Vec3 p = hit.t * dir;
  const double x = p.x() + s.camera.x(), z = p.z() + s.camera.y(), h = s.camera_height - p.y();
  Vec3 albedo = Vec3::Zero();
  switch (hit.cls) {
    case SurfaceClass::Floor: albedo = floor_albedo(m, x, z, seed); break;
    case SurfaceClass::Ceiling:
      albedo = m.ceiling_albedo * (0.96 + 0.04 * fractal_noise(x * 2.0, h * 2.0, z * 2.0, seed + 7, 2));
      break;
    case SurfaceClass::Wall: {
      const bool vertical = std::abs(hit.normal.y()) < 0.5;
      Vec3 paint = hit.source == HitSource::Opening ? s.openings[hit.index].wall_albedo : m.wall_albedo;
      if (vertical && hit.source == HitSource::Room && m.wall_stripes) {
        const double u = std::abs(hit.normal.x()) > 0.5 ? z : x;  // along the wall
        if (static_cast<int64_t>(std::floor(u / m.stripe_width)) % 2 == 0) paint = m.stripe_albedo;
      }
      albedo = paint * (0.93 + 0.07 * fractal_noise(x * 3.0, h * 3.0, z * 3.0, seed + 1, 3));
      if (vertical && h < m.baseboard_height) albedo = m.baseboard_albedo;
      break;
    }
    case SurfaceClass::Object: {
      const Furniture& f = s.furniture[hit.index];
      if (f.wood_grain) {
        const Vec3 ext = f.box.hi - f.box.lo;
        const double along = ext.x() >= ext.z() ? p.x() : p.z(), across = ext.x() >= ext.z() ? p.z() : p.x();
        albedo = f.albedo * (0.82 + 0.18 * fractal_noise(along * 2.0, across * 25.0, p.y() * 25.0, f.pattern_seed, 2));
      } else {
        albedo = f.albedo * (0.88 + 0.12 * fractal_noise(p.x() * 20.0, p.y() * 20.0, p.z() * 20.0, f.pattern_seed, 2));
      }
      break;
    }
  }
  return albedo;
}

Vec3 shade_hit(const SynthScene& s, const SceneHit& hit, const Vec3& dir) {
  const Vec3 albedo = surface_albedo(s, hit, dir);
  const Lighting& l = s.light;
  const double nl = hit.normal.dot(l.to_light);
  double light = l.ambient + l.diffuse * std::max(0.0, nl) + l.fill * std::max(0.0, -nl);
  if (hit.source == HitSource::Opening) light *= 0.8;
  return albedo * (light * l.exposure);
}

}  // namespace pagc::synth
