#include "synth/realistic_materials.h"

#include <algorithm>
#include <cmath>

#include "synth/area_light.h"
#include "synth/outdoor_view.h"
#include "synth/procedural_noise.h"
#include "synth/surface_shading.h"

namespace pagc::synth {
namespace {

using Vec3 = Eigen::Vector3d;

// Position of a wall point in a WallRect's terms: u metres along the edge, v metres above the
// rectangle's bottom edge; inside ⇔ 0 ≤ u ≤ width, 0 ≤ v ≤ height.
struct RectPoint {
  double u, v, width, height;
  bool inside() const { return u >= 0.0 && u <= width && v >= 0.0 && v <= height; }
  double border() const { return std::min({u, width - u, v, height - v}); }
};
RectPoint rect_point(const WallRect& r, double along, double y) {
  return {along - r.s0, r.y_bottom - y, r.s1 - r.s0, r.y_bottom - r.y_top};
}

Vec3 wall_finish(const SynthScene& s, double x, double z, double h, double along, uint64_t seed) {
  const RealisticLook& l = s.look;
  const Materials& m = s.materials;
  Vec3 a = m.wall_albedo;
  switch (l.wall_finish) {
    case WallFinish::Paint:
      if (m.wall_stripes && static_cast<int64_t>(std::floor(along / m.stripe_width)) % 2 == 0) a = m.stripe_albedo;
      break;
    case WallFinish::Wallpaper: {
      // A lattice of diamonds with a dot at each centre, two tones.
      const double u = along / l.wallpaper_scale, v = h / l.wallpaper_scale;
      const double fu = u - std::floor(u) - 0.5, fv = v - std::floor(v) - 0.5;
      const double d = std::abs(fu) + std::abs(fv);
      if (std::abs(d - 0.45) < 0.04 || d < 0.12) a = l.wallpaper_accent;
      break;
    }
    case WallFinish::Brick: {
      const double bh = 0.075, bw = 0.225, mortar = 0.01;
      const double row = std::floor(h / bh);
      const double off = std::fmod(row, 2.0) == 0.0 ? 0.0 : 0.5 * bw;
      const double col = std::floor((along + off) / bw);
      const double fu = along + off - col * bw, fv = h - row * bh;
      if (fu < mortar || fv < mortar) return Vec3(0.62, 0.6, 0.56);
      const double t = lattice_hash(static_cast<int64_t>(col), static_cast<int64_t>(row), 3, seed);
      a = Vec3(0.5, 0.24, 0.16) * (0.75 + 0.45 * t);
      a *= 0.85 + 0.15 * fractal_noise(along * 30.0, h * 30.0, 0.0, seed + 4, 2);
      return a;
    }
    case WallFinish::Concrete: {
      const double g = 0.5 + 0.1 * fractal_noise(along * 1.5, h * 1.5, 0.0, seed + 2, 4);
      a = Vec3(g, g * 0.99, g * 0.96) * (0.94 + 0.06 * fractal_noise(along * 8.0, h * 8.0, x + z, seed + 6, 2));
      // form-tie holes on a 0.6 × 0.5 m grid
      const double fu = std::fmod(along, 0.6) - 0.3, fv = std::fmod(h, 0.5) - 0.25;
      if (fu * fu + fv * fv < 0.012 * 0.012) a *= 0.5;
      return a;
    }
  }
  // Paint over plaster: soft blotches (rollers, patches) and the marks of living near the floor.
  a *= 0.9 + 0.1 * fractal_noise(x * 0.8, h * 0.8, z * 0.8, seed + 11, 3);
  a *= 0.95 + 0.05 * fractal_noise(x * 6.0, h * 6.0, z * 6.0, seed + 1, 2);
  if (h < 0.5) a *= 1.0 - l.dirt * (1.0 - h / 0.5) * (0.6 + 0.4 * fractal_noise(x * 4.0, h * 8.0, z * 4.0, seed + 12, 2));
  return a;
}

// The look of a room wall point that lies on a window, door or picture; false if none.
bool wall_element(const SynthScene& s, int edge, double along, double y, const Vec3& dir, SurfaceLook* out) {
  for (const Window& w : s.windows) {
    if (w.rect.edge != edge) continue;
    const RectPoint q = rect_point(w.rect, along, y);
    if (!q.inside()) continue;
    const double f = w.frame_width;
    bool frame = q.border() < f;
    const double gu = q.u - f, gw = q.width - 2 * f, gv = q.v - f, gh = q.height - 2 * f;
    for (int i = 1; i <= w.mullions; ++i)
      frame = frame || std::abs(gu - gw * i / (w.mullions + 1)) < 0.5 * f * 0.7;
    if (w.transom) frame = frame || std::abs(gv - 0.7 * gh) < 0.5 * f * 0.7;
    if (frame) {
      out->albedo = w.frame_albedo;
      out->gloss = 0.2;
      return true;
    }
    if (gv > gh * (1.0 - w.blind_drop)) {  // slats of 2.5 cm with a shadow line
      const double slat = std::fmod(gv, 0.025) / 0.025;
      out->albedo = w.blind_albedo * (slat < 0.15 ? 0.6 : 1.0);
      out->emission = 0.25 * s.look.sky_radiance * (slat < 0.15 ? 0.2 : 1.0);  // light through them
      return true;
    }
    out->lit = false;
    out->emission = outdoor_radiance(s, w, dir);
    return true;
  }
  for (const ClosedDoor& d : s.doors) {
    if (d.rect.edge != edge) continue;
    const RectPoint q = rect_point(d.rect, along, y);
    if (!q.inside()) continue;
    const double f = d.frame_width;
    if (q.u < f || q.u > q.width - f || q.v > q.height - f) {
      out->albedo = d.frame_albedo;
      out->gloss = 0.15;
      return true;
    }
    Vec3 a = d.leaf_albedo;
    if (d.wood) a *= 0.85 + 0.15 * fractal_noise(q.u * 25.0, q.v * 1.5, 0.0, 77, 2);
    // Two recessed panels: a thin darker outline.
    const double lu = q.u - f, lw = q.width - 2 * f, lv = q.v;
    for (const double p0 : {0.1, 0.55}) {
      const double pu0 = 0.15 * lw, pu1 = 0.85 * lw, pv0 = p0 * (q.height - f), pv1 = pv0 + 0.37 * (q.height - f);
      const bool edge_u = (std::abs(lu - pu0) < 0.012 || std::abs(lu - pu1) < 0.012) && lv > pv0 && lv < pv1;
      const bool edge_v = (std::abs(lv - pv0) < 0.012 || std::abs(lv - pv1) < 0.012) && lu > pu0 && lu < pu1;
      if (edge_u || edge_v) a *= 0.7;
    }
    const double hu = d.handle_at_s0 ? 0.07 : lw - 0.07;
    if (std::abs(lu - hu) < 0.06 && std::abs(lv - 1.0) < 0.012) {
      out->albedo = Vec3(0.7, 0.68, 0.62);
      out->gloss = 0.9;
      return true;
    }
    out->albedo = a;
    out->gloss = 0.1;
    return true;
  }
  for (const WallArt& art : s.art) {
    if (art.rect.edge != edge) continue;
    const RectPoint q = rect_point(art.rect, along, y);
    if (!q.inside()) continue;
    if (q.border() < art.frame_width) {
      out->albedo = art.frame_albedo;
      out->gloss = 0.3;
      return true;
    }
    // An abstract picture: a few blended noise colour fields.
    const uint64_t ps = art.pattern_seed;
    const double n1 = fractal_noise(q.u * 3.0, q.v * 3.0, 0.0, ps, 3), n2 = fractal_noise(q.u * 2.0, q.v * 2.0, 1.0, ps + 1, 2);
    const Vec3 c0(lattice_hash(1, 0, 0, ps), lattice_hash(2, 0, 0, ps), lattice_hash(3, 0, 0, ps));
    const Vec3 c1(lattice_hash(4, 0, 0, ps), lattice_hash(5, 0, 0, ps), lattice_hash(6, 0, 0, ps));
    out->albedo = (0.1 * Vec3::Ones() + 0.8 * (n1 * c0 + (1.0 - n1) * c1)) * (0.7 + 0.3 * n2);
    out->gloss = 0.25;
    return true;
  }
  return false;
}

Vec3 rug_albedo(const Rug& g, double x, double z, const Vec3& floor) {
  const double u = x - g.lo.x(), v = z - g.lo.y(), w = g.hi.x() - g.lo.x(), d = g.hi.y() - g.lo.y();
  const double border = std::min({u, w - u, v, d - v});
  Vec3 a = g.albedo;
  switch (g.pattern) {
    case 0: if (border > 0.08 && border < 0.16) a = g.accent; break;
    case 1: if (std::fmod(u, 0.3) < 0.1) a = g.accent; break;
    default: if ((static_cast<int64_t>(std::floor(u / 0.25)) + static_cast<int64_t>(std::floor(v / 0.25))) % 2 == 0) a = g.accent; break;
  }
  if (border < 0.02) a = 0.5 * (a + floor);  // fringe
  return a * (0.82 + 0.18 * fractal_noise(x * 60.0, z * 60.0, 0.0, g.pattern_seed, 2));
}

}  // namespace

SurfaceLook realistic_surface(const SynthScene& s, const SceneHit& hit, const Vec3& dir) {
  SurfaceLook out;
  const Materials& m = s.materials;
  const uint64_t seed = m.texture_seed;
  const Vec3 p = hit.t * dir;
  const double x = p.x() + s.camera.x(), z = p.z() + s.camera.y(), h = s.camera_height - p.y();
  switch (hit.source) {
    case HitSource::Room:
      if (hit.cls == SurfaceClass::Wall) {
        const Eigen::Vector2d a = s.plan[hit.index], b = s.plan[(hit.index + 1) % s.plan.size()];
        const double along = (Eigen::Vector2d(p.x(), p.z()) - a).dot((b - a).normalized());
        if (wall_element(s, hit.index, along, p.y(), dir, &out)) return out;
        const double world_along = std::abs(hit.normal.x()) > 0.5 ? z : x;
        out.albedo = h < m.baseboard_height ? m.baseboard_albedo : wall_finish(s, x, z, h, world_along, seed);
        out.gloss = h < m.baseboard_height ? 0.15 : 0.0;
        return out;
      }
      if (hit.cls == SurfaceClass::Floor) {
        out.albedo = floor_albedo(m, x, z, seed);
        out.gloss = s.look.floor_gloss;
        for (const Rug& g : s.rugs)
          if (p.x() >= g.lo.x() && p.x() <= g.hi.x() && p.z() >= g.lo.y() && p.z() <= g.hi.y()) {
            out.albedo = rug_albedo(g, p.x(), p.z(), out.albedo);
            out.gloss = 0.0;
          }
        return out;
      }
      for (const AreaLight& l : s.lights)  // ceiling: lamps are flush in it
        if (l.kind == LightKind::CeilingLamp && light_covers(l, p)) {
          out.lit = l.radiance.maxCoeff() == 0.0;  // a lamp that is off is a white diffuser
          out.albedo = Vec3(0.92, 0.92, 0.9);
          out.emission = l.radiance;
          return out;
        }
      out.albedo = surface_albedo(s, hit, dir);
      return out;
    case HitSource::Prop: {
      const Prop& pr = s.props[hit.index];
      out.gloss = pr.gloss;
      if (pr.kind == PropKind::Television) {
        // the screen: the face towards the room; the bezel and back are dark plastic
        out.albedo = pr.albedo;
        if (std::abs(hit.normal.y()) < 0.5) {
          const Vec3 q = p - 0.5 * (pr.box.lo + pr.box.hi);
          const double half_w = 0.5 * std::max(pr.box.hi.x() - pr.box.lo.x(), pr.box.hi.z() - pr.box.lo.z());
          const double across = std::abs(hit.normal.x()) > 0.5 ? q.z() : q.x();
          if (std::abs(across) < half_w - 0.02) out.albedo = Vec3(0.015, 0.015, 0.02);
        }
        return out;
      }
      if (pr.wood_grain) {
        const Vec3 ext = pr.box.hi - pr.box.lo;
        const double along = ext.x() >= ext.z() ? p.x() : p.z(), across = ext.x() >= ext.z() ? p.z() : p.x();
        out.albedo = pr.albedo * (0.8 + 0.2 * fractal_noise(along * 2.0, across * 30.0, p.y() * 30.0, pr.pattern_seed, 3));
      } else if (pr.kind == PropKind::Foliage) {
        out.albedo = pr.albedo * (0.5 + 0.8 * fractal_noise(p.x() * 25.0, p.y() * 25.0, p.z() * 25.0, pr.pattern_seed, 2));
      } else if (pr.kind == PropKind::Curtain) {
        // folds: vertical bands of light and shade
        const double u = std::abs(hit.normal.x()) > 0.5 ? p.z() : p.x();
        out.albedo = pr.albedo * (0.75 + 0.25 * std::sin(u * 45.0 + pr.pattern_seed % 7));
      } else {
        out.albedo = pr.albedo * (0.9 + 0.1 * fractal_noise(p.x() * 20.0, p.y() * 20.0, p.z() * 20.0, pr.pattern_seed, 2));
      }
      out.emission = pr.emission * s.look.lamp_radiance;
      return out;
    }
    case HitSource::Furniture:
      out.albedo = surface_albedo(s, hit, dir);
      out.gloss = s.furniture[hit.index].wood_grain ? 0.25 : 0.0;
      return out;
    default:  // openings' volumes and structures: the plain surfaces
      out.albedo = surface_albedo(s, hit, dir);
      return out;
  }
}

}  // namespace pagc::synth
