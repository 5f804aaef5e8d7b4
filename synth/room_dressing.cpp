#include "synth/room_dressing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "synth/manhattan_plan.h"
#include "synth/random_vectors.h"
#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// Tags 1..8 are the plain stages of room_generator.cpp.
enum DressingStage : uint64_t { kWindows = 9, kDoors, kLamps, kProps, kLook, kSun };

struct Edge {
  Vec2 a, dir, inward;
  double length = 0.0;
};

Edge edge_of(const geometry::FloorPlan& p, int k) {
  Edge e;
  e.a = p[k];
  const Vec2 d = p[(k + 1) % p.size()] - p[k];
  e.length = std::abs(d.x()) + std::abs(d.y());
  e.dir = d / e.length;
  e.inward = Vec2(-e.dir.y(), e.dir.x());
  return e;
}

bool boxes_overlap(const AxisBox& a, const AxisBox& b) {
  for (int i = 0; i < 3; ++i)
    if (!(a.lo[i] < b.hi[i] && b.lo[i] < a.hi[i])) return false;
  return true;
}

Vec3 grey(SplitMix64& r, double lo, double hi) {
  const double v = r.uniform(lo, hi);
  const double b = r.uniform(0.93, 1.02);  // drawn before g: see draw order in synth_rng.h
  return Vec3(v, v * r.uniform(0.97, 1.02), v * b).cwiseMin(0.95);
}
Vec3 colour(SplitMix64& r, double lo, double hi) { return uniform_vec3(r, Vec3::Constant(lo), Vec3::Constant(hi)); }
Vec3 wood(SplitMix64& r) {
  const double t = r.uniform();
  const Vec3 light(0.62, 0.45, 0.28), dark(0.25, 0.15, 0.08);
  return light + t * (dark - light);
}

class Dresser {
 public:
  Dresser(SynthScene& s, uint64_t seed) : s_(s), seed_(seed), h_c_(s.camera_height), rh_(s.room_height) {}

  void run() {
    s_.style = SynthStyle::Realistic;
    for (Furniture& f : s_.furniture)  // no draws: the same boxes, hollow below the top
      f.on_legs = f.kind == FurnitureKind::Table || f.kind == FurnitureKind::Desk ||
                  f.kind == FurnitureKind::CoffeeTable || f.kind == FurnitureKind::Stool;
    draw_look();  // first: the props' and lights' colours depend on the look's choices
    draw_windows();
    draw_doors();
    draw_lamps();
    draw_props();
    draw_sun();
  }

 private:
  // Camera-frame box against edge k: [s0, s1] along it, [d0, d1] into the room, heights h0..h1.
  AxisBox wall_box(int k, double s0, double s1, double d0, double d1, double h0, double h1) const {
    const Edge e = edge_of(s_.plan, k);
    const Vec2 p0 = e.a + s0 * e.dir + d0 * e.inward, p1 = e.a + s1 * e.dir + d1 * e.inward;
    const Vec2 lo = p0.cwiseMin(p1), hi = p0.cwiseMax(p1);
    return {Vec3(lo.x(), h_c_ - h1, lo.y()), Vec3(hi.x(), h_c_ - h0, hi.y())};
  }
  AxisBox floor_box(const Vec2& lo, const Vec2& hi, double h0, double h1) const {
    return {Vec3(lo.x(), h_c_ - h1, lo.y()), Vec3(hi.x(), h_c_ - h0, hi.y())};
  }
  WallRect wall_rect(int k, double s0, double s1, double h0, double h1) const {
    return {k, s0, s1, h_c_ - h1, h_c_ - h0};
  }

  // Inside the plan, clear of the camera and of every solid already placed.
  bool free_box(const AxisBox& b, double camera_clearance = 0.3) const {
    const Vec2 lo(b.lo.x(), b.lo.z()), hi(b.hi.x(), b.hi.z());
    if (!rect_inside_plan(s_.plan, lo, hi) || distance_to_rect(Vec2(0, 0), lo, hi) < camera_clearance) return false;
    for (const Structure& st : s_.structures)
      if (boxes_overlap(b, st.box)) return false;
    for (const Furniture& f : s_.furniture)
      if (boxes_overlap(b, f.box)) return false;
    for (const Prop& p : s_.props)
      if (boxes_overlap(b, p.box)) return false;
    return true;
  }

  // [s0, s1] × heights on wall k keeps `gap` from openings, windows, doors and art on it.
  bool free_wall(int k, double s0, double s1, double y_top, double y_bottom, double gap) const {
    auto clash = [&](int edge, double a0, double a1, double t, double b) {
      return edge == k && s0 < a1 + gap && a0 < s1 + gap && y_top < b + gap && t < y_bottom + gap;
    };
    for (const WallOpening& o : s_.openings)
      if (clash(o.edge, o.s0, o.s1, o.y_top, o.y_bottom)) return false;
    for (const Window& w : s_.windows)
      if (clash(w.rect.edge, w.rect.s0, w.rect.s1, w.rect.y_top, w.rect.y_bottom)) return false;
    for (const ClosedDoor& d : s_.doors)
      if (clash(d.rect.edge, d.rect.s0, d.rect.s1, d.rect.y_top, d.rect.y_bottom)) return false;
    for (const WallArt& a : s_.art)
      if (clash(a.rect.edge, a.rect.s0, a.rect.s1, a.rect.y_top, a.rect.y_bottom)) return false;
    return true;
  }
  // Nothing solid stands against wall k over [s0, s1] between heights h0 and h1 (within 8 cm).
  bool wall_front_clear(int k, double s0, double s1, double h0, double h1) const {
    const AxisBox probe = wall_box(k, s0, s1, 0.0, 0.08, h0, h1);
    for (const Structure& st : s_.structures)
      if (boxes_overlap(probe, st.box)) return false;
    for (const Furniture& f : s_.furniture)
      if (boxes_overlap(probe, f.box)) return false;
    for (const Prop& p : s_.props)
      if (boxes_overlap(probe, p.box)) return false;
    return true;
  }

  int pick_edge(SplitMix64& r, double min_length) const {
    std::vector<double> w;
    bool any = false;
    for (size_t k = 0; k < s_.plan.size(); ++k) {
      const double len = edge_of(s_.plan, static_cast<int>(k)).length;
      w.push_back(len >= min_length ? len : 0.0);
      any = any || len >= min_length;
    }
    return any ? static_cast<int>(r.pick(w)) : -1;
  }

  Prop prop(PropKind kind, PropShape shape, const AxisBox& b, const Vec3& albedo, SplitMix64& r) const {
    Prop p;
    p.kind = kind;
    p.shape = shape;
    p.box = b;
    p.albedo = albedo;
    p.pattern_seed = static_cast<uint32_t>(r.next() >> 32);
    return p;
  }

  void draw_look() {
    SplitMix64 r = stage_stream(seed_, kLook);
    RealisticLook& l = s_.look;
    l.wall_finish = static_cast<WallFinish>(r.pick({0.6, 0.2, 0.1, 0.1}));
    l.wallpaper_accent = s_.materials.wall_albedo.cwiseProduct(uniform_vec3(r, Vec3::Constant(0.7), Vec3::Constant(1.1))).cwiseMin(0.95);
    l.wallpaper_scale = r.uniform(0.08, 0.3);
    l.dirt = r.chance(0.6) ? r.uniform(0.05, 0.25) : 0.0;
    switch (s_.materials.floor_style) {
      case FloorStyle::Wood: l.floor_gloss = r.chance(0.6) ? r.uniform(0.2, 0.7) : 0.0; break;
      case FloorStyle::Tile: l.floor_gloss = r.uniform(0.3, 0.9); break;
      case FloorStyle::Carpet: l.floor_gloss = 0.0; break;
    }
    l.ambient = r.uniform(0.15, 0.45);
    l.exposure_bias = r.uniform(0.75, 1.3);
    // Daylight from blue-grey overcast to a bright clear sky; lamps from warm 2700 K to neutral.
    const double sky = r.uniform(3.0, 8.0), blue = r.uniform(0.0, 0.25);
    l.sky_radiance = sky * Vec3(1.0 - blue, 1.0 - 0.4 * blue, 1.0);
    const double warm = r.uniform(0.0, 1.0);
    l.lamp_radiance = r.uniform(25.0, 60.0) * Vec3(1.0, 0.93 - 0.13 * warm, 0.85 - 0.3 * warm);
    l.lamps_on = !r.chance(0.25);  // off only where a window lights the room (draw_lamps)
  }

  // A clear day in a third of the rooms with windows: the sun low enough to reach in (15–50°).
  void draw_sun() {
    SplitMix64 r = stage_stream(seed_, kSun);
    if (s_.windows.empty() || !r.chance(0.35)) return;
    const double elevation = r.uniform(15.0, 50.0) * 3.14159265358979323846 / 180.0;
    const double azimuth = r.uniform(-3.14159265358979323846, 3.14159265358979323846);
    s_.look.to_sun = Vec3(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation),
                          std::cos(elevation) * std::cos(azimuth));
    s_.look.sun_irradiance = r.uniform(1.5, 4.0);
  }

  void draw_windows() {
    SplitMix64 r = stage_stream(seed_, kWindows);
    const int count = static_cast<int>(r.pick({0.15, 0.35, 0.3, 0.2}));
    for (int i = 0; i < count; ++i) {
      for (int attempt = 0; attempt < 20; ++attempt) {
        const bool tall = r.chance(0.15);  // french window down to the floor
        const double w = r.uniform(0.6, 2.4);
        const double sill = tall ? 0.02 : r.uniform(0.3, 1.0);
        const double top = std::min(rh_ - 0.1, r.uniform(1.9, 2.5));
        if (top - sill < 0.5) continue;
        const int k = pick_edge(r, w + 0.4);
        if (k < 0) break;
        const Edge e = edge_of(s_.plan, k);
        const double s0 = r.uniform(0.2, e.length - w - 0.2), s1 = s0 + w;
        const WallRect rect = wall_rect(k, s0, s1, sill, top);
        if (!free_wall(k, s0, s1, rect.y_top, rect.y_bottom, 0.25) || !wall_front_clear(k, s0, s1, sill, top)) continue;
        Window win;
        win.rect = rect;
        win.frame_width = r.uniform(0.04, 0.09);
        win.mullions = w > 1.2 ? r.uniform_int(0, 2) : r.uniform_int(0, 1);
        win.transom = r.chance(0.3);
        win.frame_albedo = r.chance(0.7) ? grey(r, 0.8, 0.93) : wood(r);
        win.blind_drop = r.chance(0.25) ? r.uniform(0.15, 0.7) : 0.0;
        win.blind_albedo = grey(r, 0.7, 0.9);
        win.view_seed = static_cast<uint32_t>(r.next() >> 32);
        s_.windows.push_back(win);
        const int index = static_cast<int>(s_.windows.size()) - 1;
        // The glass is an area light facing into the room with the sky's mean radiance.
        AreaLight light;
        light.shape = LightShape::Rectangle;
        const double fw = win.frame_width;
        const Vec2 mid = e.a + 0.5 * (s0 + s1) * e.dir;
        light.centre = Vec3(mid.x(), 0.5 * (rect.y_top + rect.y_bottom), mid.y());
        light.half_u = Vec3(e.dir.x(), 0.0, e.dir.y()) * (0.5 * w - fw);
        light.half_v = Vec3(0.0, 0.5 * (rect.y_bottom - rect.y_top) - fw, 0.0);
        light.normal = Vec3(e.inward.x(), 0.0, e.inward.y());
        light.radiance = 0.6 * (1.0 - 0.75 * win.blind_drop) * s_.look.sky_radiance;
        light.window = index;
        light.kind = LightKind::Window;
        s_.lights.push_back(light);
        if (r.chance(0.45)) add_curtains(r, k, s0, s1, top);
        break;
      }
    }
  }

  void add_curtains(SplitMix64& r, int k, double s0, double s1, double top) {
    const double width = r.uniform(0.25, 0.45), thick = r.uniform(0.04, 0.08), off = 0.03;
    const double h1 = std::min(rh_ - 0.02, top + r.uniform(0.05, 0.25)), h0 = r.chance(0.6) ? 0.01 : 0.4;
    const Vec3 c = colour(r, 0.2, 0.85);
    const AxisBox left = wall_box(k, s0 - 0.5 * width, s0 + 0.5 * width, off, off + thick, h0, h1);
    const AxisBox right = wall_box(k, s1 - 0.5 * width, s1 + 0.5 * width, off, off + thick, h0, h1);
    if (!free_box(left) || !free_box(right)) return;
    s_.props.push_back(prop(PropKind::Curtain, PropShape::Box, left, c, r));
    s_.props.push_back(prop(PropKind::Curtain, PropShape::Box, right, c, r));
  }

  void draw_doors() {
    SplitMix64 r = stage_stream(seed_, kDoors);
    const int count = static_cast<int>(r.pick({0.45, 0.4, 0.15}));
    for (int i = 0; i < count; ++i) {
      for (int attempt = 0; attempt < 20; ++attempt) {
        const double w = r.uniform(0.75, 0.95), h = std::min(rh_ - 0.1, r.uniform(2.0, 2.15));
        const int k = pick_edge(r, w + 0.3);
        if (k < 0) break;
        const Edge e = edge_of(s_.plan, k);
        const double s0 = r.uniform(0.1, e.length - w - 0.1), s1 = s0 + w;
        const WallRect rect = wall_rect(k, s0, s1, 0.0, h);
        if (!free_wall(k, s0, s1, rect.y_top, rect.y_bottom, 0.15) || !wall_front_clear(k, s0, s1, 0.0, h)) continue;
        ClosedDoor d;
        d.rect = rect;
        d.frame_width = r.uniform(0.05, 0.09);
        d.wood = r.chance(0.4);
        d.leaf_albedo = d.wood ? wood(r) : grey(r, 0.7, 0.92);
        d.frame_albedo = r.chance(0.7) ? grey(r, 0.8, 0.93) : d.leaf_albedo * 0.9;
        d.handle_at_s0 = r.chance(0.5);
        s_.doors.push_back(d);
        break;
      }
    }
    // Doorways: some show their leaf swung open into the room, square to the wall at a jamb.
    for (const WallOpening& o : s_.openings) {
      if (o.kind != OpeningKind::Doorway || !r.chance(0.6)) continue;
      const bool at_s0 = r.chance(0.5);
      const double thick = 0.04, w = o.s1 - o.s0 - 0.02, h = h_c_ - o.y_top - 0.01;
      const Vec3 c = r.chance(0.4) ? wood(r) : grey(r, 0.7, 0.92);
      const double s = at_s0 ? o.s0 - thick : o.s1;
      const AxisBox leaf = wall_box(o.edge, s, s + thick, 0.01, 0.01 + w, 0.01, h);
      if (!free_box(leaf)) continue;
      Prop p = prop(PropKind::DoorLeaf, PropShape::Box, leaf, c, r);
      p.wood_grain = c.x() > c.z() * 1.4;
      s_.props.push_back(p);
    }
  }

  void draw_lamps() {
    SplitMix64 r = stage_stream(seed_, kLamps);
    double area = 0.0;
    for (size_t k = 0; k < s_.plan.size(); ++k) {
      const Vec2 a = s_.plan[k], b = s_.plan[(k + 1) % s_.plan.size()];
      area += 0.5 * (a.x() * b.y() - b.x() * a.y());
    }
    const int count = std::min(4, 1 + static_cast<int>(area / 14.0));
    Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const Vec2& v : s_.plan) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const double h_u = s_.ceiling_distance();
    if (s_.windows.empty()) s_.look.lamps_on = true;
    const bool disc = r.chance(0.5);
    const double size_u = disc ? r.uniform(0.12, 0.3) : r.uniform(0.15, 0.35);
    const double size_v = disc ? size_u : (r.chance(0.3) ? r.uniform(0.08, 0.15) : size_u);
    const bool along_x = r.chance(0.5);
    for (int i = 0; i < count; ++i) {
      // The first lamp must exist (a room without windows has no other light): later attempts
      // relax the wall margin; the last resort is a small lamp above the camera.
      const int attempts = i == 0 ? 120 : 40;
      for (int attempt = 0; attempt <= attempts; ++attempt) {
        const bool last = i == 0 && attempt == attempts;
        if (attempt == attempts && !last) break;
        const Vec2 c = last ? Vec2(0.0, 0.0) : uniform_vec2(r, lo, hi);
        const Vec2 ext = last ? Vec2(0.1, 0.1) : along_x ? Vec2(size_u, size_v) : Vec2(size_v, size_u);
        const double margin = last ? 0.0 : attempt < 40 ? 0.4 : 0.1;
        if (!rect_inside_plan(s_.plan, c - ext - Vec2(margin, margin), c + ext + Vec2(margin, margin))) continue;
        const AxisBox foot{Vec3(c.x() - ext.x(), -h_u, c.y() - ext.y()), Vec3(c.x() + ext.x(), -h_u + 0.5, c.y() + ext.y())};
        bool clash = false;
        for (const Structure& st : s_.structures) clash = clash || boxes_overlap(foot, st.box);
        for (const AreaLight& l : s_.lights)
          clash = clash || (l.kind == LightKind::CeilingLamp && std::hypot(l.centre.x() - c.x(), l.centre.z() - c.y()) < 1.2);
        if (clash && !last) continue;
        AreaLight l;
        l.shape = disc ? LightShape::Disc : LightShape::Rectangle;
        l.centre = Vec3(c.x(), -h_u, c.y());
        l.half_u = Vec3(ext.x(), 0.0, 0.0);
        l.half_v = Vec3(0.0, 0.0, ext.y());
        l.normal = Vec3(0.0, 1.0, 0.0);  // facing down (y down)
        l.radiance = s_.look.lamps_on ? s_.look.lamp_radiance : Vec3::Zero();
        s_.lights.push_back(l);
        break;
      }
    }
  }

  void draw_props() {
    SplitMix64 r = stage_stream(seed_, kProps);
    if (r.chance(0.25)) add_kitchen(r);
    const int shelves = r.uniform_int(0, 2);
    for (int i = 0; i < shelves; ++i) add_wall_shelf(r);
    if (r.chance(0.35)) add_television(r);
    const int plants = r.uniform_int(0, 2);
    for (int i = 0; i < plants; ++i) add_plant(r);
    if (r.chance(0.3)) add_floor_lamp(r);
    if (r.chance(0.5)) add_rug(r);
    const int art = r.uniform_int(0, 3);
    for (int i = 0; i < art; ++i) add_art(r);
    if (r.chance(0.4)) add_table_lamp(r);
    const double fixture = r.uniform();
    if (fixture < 0.25) add_ceiling_fan(r);
    else if (fixture < 0.45) add_pendant(r);
  }

  // A point under the ceiling for a hanging fixture of half-size `half`: 0.5 m from the walls,
  // 0.6 m from the flush lamps, not under a beam.
  bool ceiling_spot(SplitMix64& r, double half, Vec2* c) const {
    for (int attempt = 0; attempt < 20; ++attempt) {
      if (!floor_spot(r, Vec2(half, half), 0.5, c)) return false;
      bool clash = false;
      const AxisBox column{Vec3(c->x() - half, -s_.ceiling_distance(), c->y() - half), Vec3(c->x() + half, h_c_, c->y() + half)};
      for (const Structure& st : s_.structures) clash = clash || (st.kind == StructureKind::Beam && boxes_overlap(column, st.box));
      for (const AreaLight& l : s_.lights)
        clash = clash || (l.kind == LightKind::CeilingLamp && std::hypot(l.centre.x() - c->x(), l.centre.z() - c->y()) < 0.6 + half);
      if (!clash) return true;
    }
    return false;
  }

  // A ceiling fan: down-rod, motor hub and four axis-aligned blades, 30–50 cm below the ceiling,
  // kept at least 0.3 m above the camera.
  void add_ceiling_fan(SplitMix64& r) {
    const double drop = r.uniform(0.3, 0.5), blade = r.uniform(0.5, 0.65), h = rh_ - drop;
    if (h - 0.12 < h_c_ + 0.3) return;
    Vec2 c;
    if (!ceiling_spot(r, blade, &c)) return;
    const AxisBox all = floor_box(c - Vec2(blade, blade), c + Vec2(blade, blade), h - 0.12, rh_);
    if (!free_box(all)) return;
    const Vec3 body = r.chance(0.5) ? grey(r, 0.75, 0.92) : wood(r);
    const Vec3 blades = r.chance(0.5) ? body : wood(r);
    s_.props.push_back(prop(PropKind::CeilingFixture, PropShape::Cylinder,
                            floor_box(c - Vec2(0.015, 0.015), c + Vec2(0.015, 0.015), h, rh_), body, r));
    s_.props.push_back(prop(PropKind::CeilingFixture, PropShape::Cylinder,
                            floor_box(c - Vec2(0.1, 0.1), c + Vec2(0.1, 0.1), h - 0.12, h), body, r));
    const double w = 0.06, t = 0.012, y0 = h - 0.05;
    for (int k = 0; k < 4; ++k) {
      const Vec2 dir = k == 0 ? Vec2(1, 0) : k == 1 ? Vec2(-1, 0) : k == 2 ? Vec2(0, 1) : Vec2(0, -1);
      const Vec2 across(dir.y(), dir.x());
      const Vec2 p0 = c + 0.08 * dir - w * across, p1 = c + blade * dir + w * across;
      Prop b = prop(PropKind::CeilingFixture, PropShape::Box, floor_box(p0.cwiseMin(p1), p0.cwiseMax(p1), y0, y0 + t), blades, r);
      b.wood_grain = blades.x() > blades.z() * 1.4;
      s_.props.push_back(b);
    }
  }

  // A pendant lamp: a cord and a shade 0.3–0.8 m below the ceiling, lit from under the shade.
  void add_pendant(SplitMix64& r) {
    const double sr = r.uniform(0.12, 0.25), sh = r.uniform(0.12, 0.3), cord = r.uniform(0.3, 0.8);
    const double top = rh_ - cord, bottom = top - sh;
    if (bottom < h_c_ + 0.3) return;
    Vec2 c;
    if (!ceiling_spot(r, sr, &c)) return;
    const AxisBox all = floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), bottom, rh_);
    if (!free_box(all)) return;
    s_.props.push_back(prop(PropKind::CeilingFixture, PropShape::Cylinder,
                            floor_box(c - Vec2(0.008, 0.008), c + Vec2(0.008, 0.008), top, rh_), Vec3(0.1, 0.1, 0.1), r));
    Prop shade = prop(PropKind::LampShade, PropShape::Cylinder, floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), bottom, top),
                      r.chance(0.5) ? grey(r, 0.05, 0.9) : colour(r, 0.2, 0.8), r);
    shade.emission = s_.look.lamps_on ? 0.03 : 0.0;
    s_.props.push_back(shade);
    if (!s_.look.lamps_on) return;
    AreaLight l;
    l.kind = LightKind::Pendant;
    l.shape = LightShape::Disc;
    l.centre = Vec3(c.x(), h_c_ - bottom + 0.001, c.y());
    l.half_u = Vec3(0.9 * sr, 0.0, 0.0);
    l.half_v = Vec3(0.0, 0.0, 0.9 * sr);
    l.normal = Vec3(0.0, 1.0, 0.0);
    l.radiance = 0.6 * s_.look.lamp_radiance;
    s_.lights.push_back(l);
  }

  // A lamp standing on a cabinet, desk or table near one of its corners.
  void add_table_lamp(SplitMix64& r) {
    std::vector<int> hosts;
    for (size_t i = 0; i < s_.furniture.size(); ++i) {
      const Furniture& f = s_.furniture[i];
      const bool low = h_c_ - f.box.lo.y() < 1.1;
      if (low && (f.kind == FurnitureKind::Cabinet || f.kind == FurnitureKind::Desk || f.kind == FurnitureKind::Table))
        hosts.push_back(static_cast<int>(i));
    }
    if (hosts.empty()) return;
    const Furniture& f = s_.furniture[hosts[r.uniform_int(0, static_cast<int>(hosts.size()) - 1)]];
    const double sr = r.uniform(0.1, 0.17), sh = r.uniform(0.16, 0.24), stem = r.uniform(0.22, 0.35);
    const Vec2 lo(f.box.lo.x() + sr + 0.03, f.box.lo.z() + sr + 0.03), hi(f.box.hi.x() - sr - 0.03, f.box.hi.z() - sr - 0.03);
    if (!(lo.x() < hi.x() && lo.y() < hi.y())) return;
    const double cy = r.chance(0.5) ? lo.y() : hi.y();  // before x: see draw order in synth_rng.h
    const Vec2 c(r.chance(0.5) ? lo.x() : hi.x(), cy);
    const double top = h_c_ - f.box.lo.y();  // the furniture's top, height above the floor
    if (top + stem + sh > rh_ - 0.1) return;
    const AxisBox all = floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), top, top + stem + sh);
    if (!free_box(all)) return;
    const Vec3 body = r.chance(0.5) ? grey(r, 0.1, 0.9) : colour(r, 0.2, 0.7);
    s_.props.push_back(prop(PropKind::LampStand, PropShape::Cylinder,
                            floor_box(c - Vec2(0.06, 0.06), c + Vec2(0.06, 0.06), top, top + 0.03), body, r));
    s_.props.push_back(prop(PropKind::LampStand, PropShape::Cylinder,
                            floor_box(c - Vec2(0.012, 0.012), c + Vec2(0.012, 0.012), top + 0.03, top + stem), body, r));
    Prop shade = prop(PropKind::LampShade, PropShape::Cylinder,
                      floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), top + stem, top + stem + sh), grey(r, 0.75, 0.92), r);
    shade.emission = s_.look.lamps_on ? 0.04 : 0.0;
    s_.props.push_back(shade);
    if (!s_.look.lamps_on) return;
    AreaLight l;
    l.kind = LightKind::TableLamp;
    l.shape = LightShape::Disc;
    l.centre = Vec3(c.x(), h_c_ - (top + stem) + 0.001, c.y());
    l.half_u = Vec3(0.9 * sr, 0.0, 0.0);
    l.half_v = Vec3(0.0, 0.0, 0.9 * sr);
    l.normal = Vec3(0.0, 1.0, 0.0);
    l.radiance = 0.5 * s_.look.lamp_radiance;
    s_.lights.push_back(l);
  }

  void add_kitchen(SplitMix64& r) {
    for (int attempt = 0; attempt < 15; ++attempt) {
      const double len = r.uniform(1.6, 3.6);
      const int k = pick_edge(r, len + 0.2);
      if (k < 0) return;
      const Edge e = edge_of(s_.plan, k);
      const double s0 = r.uniform(0.05, e.length - len - 0.05), s1 = s0 + len;
      const AxisBox base = wall_box(k, s0, s1, 0.0, 0.6, 0.0, 0.88);
      const AxisBox top = wall_box(k, s0, s1, 0.0, 0.63, 0.88, 0.92);
      if (!free_wall(k, s0, s1, h_c_ - 0.92, h_c_, 0.1) || !free_box(base) || !free_box(top)) continue;
      const Vec3 front = r.chance(0.5) ? grey(r, 0.75, 0.93) : (r.chance(0.5) ? wood(r) : colour(r, 0.2, 0.6));
      const Vec3 stone = r.chance(0.5) ? grey(r, 0.15, 0.4) : grey(r, 0.6, 0.85);
      Prop b = prop(PropKind::BaseCabinet, PropShape::Box, base, front, r);
      b.wood_grain = front.x() > front.z() * 1.4;
      s_.props.push_back(b);
      Prop t = prop(PropKind::Worktop, PropShape::Box, top, stone, r);
      t.gloss = 0.6;
      s_.props.push_back(t);
      const double u0 = 1.45, u1 = std::min(rh_ - 0.05, 2.2);
      const AxisBox upper = wall_box(k, s0, s1, 0.0, 0.35, u0, u1);
      if (u1 - u0 > 0.4 && free_wall(k, s0, s1, h_c_ - u1, h_c_ - u0, 0.05) && free_box(upper)) {
        Prop u = prop(PropKind::WallCabinet, PropShape::Box, upper, front, r);
        u.wood_grain = b.wood_grain;
        s_.props.push_back(u);
      }
      return;
    }
  }

  void add_wall_shelf(SplitMix64& r) {
    for (int attempt = 0; attempt < 15; ++attempt) {
      const double len = r.uniform(0.6, 1.4), depth = r.uniform(0.2, 0.3), h = r.uniform(1.1, 1.8);
      const int k = pick_edge(r, len + 0.2);
      if (k < 0) return;
      const Edge e = edge_of(s_.plan, k);
      const double s0 = r.uniform(0.05, e.length - len - 0.05), s1 = s0 + len;
      const AxisBox plank = wall_box(k, s0, s1, 0.0, depth, h, h + 0.025);
      const AxisBox space = wall_box(k, s0, s1, 0.0, depth, h - 0.05, h + 0.35);
      if (!free_wall(k, s0, s1, h_c_ - h - 0.35, h_c_ - h + 0.05, 0.05) || !free_box(space) || h + 0.4 > rh_) continue;
      const Vec3 c = r.chance(0.6) ? wood(r) : grey(r, 0.2, 0.9);
      Prop p = prop(PropKind::WallShelf, PropShape::Box, plank, c, r);
      p.wood_grain = c.x() > c.z() * 1.4;
      p.group_box = space;
      const size_t shelf = s_.props.size();
      s_.props.push_back(p);
      // Books and boxes standing on it, left to right with small gaps.
      double s = s0 + r.uniform(0.02, 0.15);
      while (true) {
        const double w = r.uniform(0.03, 0.16), hh = r.uniform(0.12, 0.3), d = r.uniform(0.12, depth - 0.02);
        if (s + w > s1 - 0.02) break;
        const AxisBox item = wall_box(k, s, s + w, 0.01, 0.01 + d, h + 0.025, h + 0.025 + hh);
        s_.props.push_back(prop(PropKind::ShelfItem, PropShape::Box, item, colour(r, 0.08, 0.75), r));
        s += w + (r.chance(0.3) ? r.uniform(0.05, 0.25) : 0.003);
      }
      s_.props[shelf].group_end = static_cast<int>(s_.props.size());
      return;
    }
  }

  void add_television(SplitMix64& r) {
    for (int attempt = 0; attempt < 15; ++attempt) {
      const double w = r.uniform(0.8, 1.45), h = w * 9.0 / 16.0, c = r.uniform(1.05, 1.45);
      const int k = pick_edge(r, w + 0.3);
      if (k < 0) return;
      const Edge e = edge_of(s_.plan, k);
      const double s0 = r.uniform(0.1, e.length - w - 0.1), s1 = s0 + w;
      const AxisBox tv = wall_box(k, s0, s1, 0.0, 0.05, c - 0.5 * h, c + 0.5 * h);
      if (!free_wall(k, s0, s1, h_c_ - c - 0.5 * h, h_c_ - c + 0.5 * h, 0.05) || !free_box(tv)) continue;
      Prop p = prop(PropKind::Television, PropShape::Box, tv, Vec3(0.03, 0.03, 0.035), r);
      p.gloss = 0.9;
      s_.props.push_back(p);
      return;
    }
  }

  // A free floor position for a footprint of half-size `half` at least `margin` from the walls.
  bool floor_spot(SplitMix64& r, const Vec2& half, double margin, Vec2* c) const {
    Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const Vec2& v : s_.plan) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    for (int i = 0; i < 30; ++i) {
      const Vec2 q = uniform_vec2(r, lo, hi);
      const Vec2 m(margin, margin);
      if (rect_inside_plan(s_.plan, q - half - m, q + half + m)) {
        *c = q;
        return true;
      }
    }
    return false;
  }

  void add_plant(SplitMix64& r) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      const double pr = r.uniform(0.1, 0.22), ph = r.uniform(0.2, 0.45);
      const double fr = r.uniform(0.22, 0.45), fh = r.uniform(0.3, 0.8);
      Vec2 c;
      if (!floor_spot(r, Vec2(fr, fr), 0.02, &c)) return;
      const AxisBox pot = floor_box(c - Vec2(pr, pr), c + Vec2(pr, pr), 0.0, ph);
      const AxisBox leaves = floor_box(c - Vec2(fr, fr), c + Vec2(fr, fr), ph - 0.05, ph - 0.05 + fh);
      if (ph - 0.05 + fh > rh_ - 0.1 || !free_box(pot) || !free_box(leaves)) continue;
      const Vec3 clay = r.chance(0.5) ? Vec3(0.55, 0.3, 0.18) : grey(r, 0.1, 0.9);
      s_.props.push_back(prop(PropKind::PlantPot, PropShape::Cylinder, pot, clay, r));
      const Vec3 green = uniform_vec3(r, Vec3(0.05, 0.18, 0.04), Vec3(0.15, 0.35, 0.12));
      s_.props.push_back(prop(PropKind::Foliage, PropShape::Ellipsoid, leaves, green, r));
      return;
    }
  }

  void add_floor_lamp(SplitMix64& r) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      const double sr = r.uniform(0.16, 0.25), h = r.uniform(1.3, 1.65), sh = r.uniform(0.22, 0.35);
      Vec2 c;
      if (!floor_spot(r, Vec2(sr, sr), 0.05, &c) || h + 0.1 > rh_) return;
      const AxisBox stand = floor_box(c - Vec2(0.015, 0.015), c + Vec2(0.015, 0.015), 0.0, h - sh);
      const AxisBox base = floor_box(c - Vec2(0.13, 0.13), c + Vec2(0.13, 0.13), 0.0, 0.03);
      const AxisBox shade = floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), h - sh, h);
      const AxisBox all = floor_box(c - Vec2(sr, sr), c + Vec2(sr, sr), 0.0, h);
      if (!free_box(all)) continue;
      const Vec3 metal = grey(r, 0.05, 0.6);
      s_.props.push_back(prop(PropKind::LampStand, PropShape::Cylinder, base, metal, r));
      s_.props.push_back(prop(PropKind::LampStand, PropShape::Cylinder, stand, metal, r));
      Prop p = prop(PropKind::LampShade, PropShape::Cylinder, shade, grey(r, 0.75, 0.92), r);
      p.emission = s_.look.lamps_on ? 0.04 : 0.0;
      s_.props.push_back(p);
      if (s_.look.lamps_on) {  // the shade lights the floor around it: a disc 1 mm under its rim
        AreaLight l;
        l.kind = LightKind::FloorLamp;
        l.shape = LightShape::Disc;
        l.centre = Vec3(c.x(), h_c_ - (h - sh) + 0.001, c.y());
        l.half_u = Vec3(0.9 * sr, 0.0, 0.0);
        l.half_v = Vec3(0.0, 0.0, 0.9 * sr);
        l.normal = Vec3(0.0, 1.0, 0.0);
        l.radiance = 0.5 * s_.look.lamp_radiance;
        s_.lights.push_back(l);
      }
      return;
    }
  }

  void add_rug(SplitMix64& r) {
    const Vec2 half = uniform_vec2(r, Vec2(0.6, 0.4), Vec2(1.5, 1.0));
    Vec2 c;
    if (!floor_spot(r, half, 0.25, &c)) return;
    Rug g;
    g.lo = c - half;
    g.hi = c + half;
    g.albedo = colour(r, 0.15, 0.7);
    g.accent = colour(r, 0.3, 0.9);
    g.pattern = r.uniform_int(0, 2);
    g.pattern_seed = static_cast<uint32_t>(r.next() >> 32);
    s_.rugs.push_back(g);
  }

  void add_art(SplitMix64& r) {
    for (int attempt = 0; attempt < 15; ++attempt) {
      const double w = r.uniform(0.3, 1.2), h = r.uniform(0.3, 0.9), c = r.uniform(1.35, 1.7);
      const double h0 = c - 0.5 * h, h1 = c + 0.5 * h;
      if (h1 > rh_ - 0.15) continue;
      const int k = pick_edge(r, w + 0.3);
      if (k < 0) return;
      const Edge e = edge_of(s_.plan, k);
      const double s0 = r.uniform(0.15, e.length - w - 0.15), s1 = s0 + w;
      if (!free_wall(k, s0, s1, h_c_ - h1, h_c_ - h0, 0.15) || !wall_front_clear(k, s0, s1, h0, h1)) continue;
      WallArt a;
      a.rect = wall_rect(k, s0, s1, h0, h1);
      a.frame_width = r.uniform(0.015, 0.05);
      a.frame_albedo = r.chance(0.5) ? wood(r) : grey(r, 0.05, 0.9);
      a.pattern_seed = static_cast<uint32_t>(r.next() >> 32);
      s_.art.push_back(a);
      return;
    }
  }

  SynthScene& s_;
  uint64_t seed_;
  double h_c_, rh_;
};

}  // namespace

void dress_room(SynthScene& scene, uint64_t seed) { Dresser(scene, seed).run(); }

}  // namespace pagc::synth
