#include "synth/room_generator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "synth/manhattan_plan.h"
#include "synth/room_dressing.h"
#include "synth/random_vectors.h"
#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

using geometry::FloorPlan;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// Each stage draws from its own stream, so that a stage's retries or an option that turns a stage
// off leave the other stages' draws unchanged.
enum StreamTag : uint64_t { kShape = 1, kHeights, kCamera, kOpenings, kStructures, kFurniture, kMaterials, kLight };

SplitMix64 stream(uint64_t seed, StreamTag tag) {
  return SplitMix64(mix64(seed ^ (0xA0761D6478BD642FULL * static_cast<uint64_t>(tag))));
}

struct Edge {
  Vec2 a, dir;  // start and unit direction (exactly ±1 along one axis)
  double length = 0.0;
  Vec2 inward, outward;
};

Edge edge_of(const FloorPlan& p, int k) {
  Edge e;
  e.a = p[k];
  const Vec2 d = p[(k + 1) % p.size()] - p[k];
  e.length = std::abs(d.x()) + std::abs(d.y());  // axis-aligned: exact
  e.dir = d / e.length;
  e.inward = Vec2(-e.dir.y(), e.dir.x());  // the room is left of a CCW edge
  e.outward = -e.inward;
  return e;
}

// The two corners of a rectangle spanned along an edge: [s0, s1] along it, `depth` to one side.
void edge_rect(const Edge& e, double s0, double s1, const Vec2& side, double depth, Vec2* lo, Vec2* hi) {
  const Vec2 p0 = e.a + s0 * e.dir;
  const Vec2 p1 = e.a + s1 * e.dir + depth * side;
  *lo = p0.cwiseMin(p1);
  *hi = p0.cwiseMax(p1);
}

bool boxes_overlap(const AxisBox& a, const AxisBox& b) {
  for (int i = 0; i < 3; ++i)
    if (!(a.lo[i] < b.hi[i] && b.lo[i] < a.hi[i])) return false;
  return true;
}

Vec3 jitter(SplitMix64& r, const Vec3& c, double lo, double hi) {
  return c.cwiseProduct(uniform_vec3(r, Vec3::Constant(lo), Vec3::Constant(hi))).cwiseMin(0.95);
}

Vec3 wood_tone(SplitMix64& r) {
  const double t = r.uniform();
  const Vec3 light(0.62, 0.45, 0.28), dark(0.28, 0.17, 0.09);
  return jitter(r, light + t * (dark - light), 0.92, 1.08);
}

Vec3 paint(SplitMix64& r) {
  const double v = r.uniform(0.6, 0.9);
  return jitter(r, Vec3(v, v, v), 0.88, 1.05);
}

Vec3 muted(SplitMix64& r) { return uniform_vec3(r, Vec3::Constant(0.15), Vec3::Constant(0.65)); }

class Generator {
 public:
  Generator(uint64_t seed, const RoomGeneratorOptions& o) : seed_(seed), o_(o) { s_.seed = seed; }

  SynthScene run() {
    draw_shape();
    draw_heights();
    draw_camera();
    s_.plan.clear();
    for (const Vec2& v : s_.plan_world) s_.plan.push_back(v - s_.camera);
    if (o_.openings) draw_openings();
    if (o_.structures) draw_structures();
    if (o_.furniture) draw_furniture();
    draw_materials();
    draw_light();
    return s_;
  }

 private:
  // Camera-frame box over a world footprint between two heights above the floor.
  AxisBox box(const Vec2& lo, const Vec2& hi, double h0, double h1) const {
    const double hc = s_.camera_height;
    return {Vec3(lo.x() - s_.camera.x(), hc - h1, lo.y() - s_.camera.y()),
            Vec3(hi.x() - s_.camera.x(), hc - h0, hi.y() - s_.camera.y())};
  }

  int pick_edge(SplitMix64& r, double min_length) const {
    std::vector<double> w;
    bool any = false;
    for (size_t k = 0; k < s_.plan_world.size(); ++k) {
      const double len = edge_of(s_.plan_world, static_cast<int>(k)).length;
      w.push_back(len >= min_length ? len : 0.0);
      any = any || len >= min_length;
    }
    return any ? static_cast<int>(r.pick(w)) : -1;
  }

  // [s0, s1] on edge k keeps `gap` from every opening on that edge.
  bool clear_of_openings(int k, double s0, double s1, double gap) const {
    for (const WallOpening& o : s_.openings)
      if (o.edge == k && s0 < o.s1 + gap && o.s0 < s1 + gap) return false;
    return true;
  }

  void draw_shape() {
    SplitMix64 r = stream(seed_, kShape);
    s_.shape = static_cast<RoomShape>(r.pick(std::vector<double>(o_.shape_weights.begin(), o_.shape_weights.end())));
    const bool box_room = s_.shape == RoomShape::Box;
    const double w = box_room ? r.uniform(2.5, 7.0) : r.uniform(4.0, 10.0);
    const double d = box_room ? r.uniform(2.5, 7.0) : r.uniform(4.0, 10.0);
    std::array<CornerNotch, 4> c{};
    std::array<EdgeNotch, 4> e{};
    const int k = r.uniform_int(0, 3);
    auto notch = [&](int corner) { c[corner % 4] = {true, r.uniform(0.25, 0.45) * w, r.uniform(0.25, 0.45) * d}; };
    auto pocket = [&](int side, double d_lo, double d_hi) {
      side %= 4;
      const double len = side % 2 == 0 ? w : d, across = side % 2 == 0 ? d : w;
      const double width = r.uniform(0.3, 0.5) * len;
      const double start = r.uniform(0.2 * len, 0.8 * len - width);
      e[side] = {true, start, start + width, r.uniform(d_lo, d_hi) * across};
    };
    switch (s_.shape) {
      case RoomShape::Box: break;
      case RoomShape::L: notch(k); break;
      case RoomShape::T: notch(k); notch(k + 1); break;  // both corners of side k
      case RoomShape::S: notch(k); notch(k + 2); break;  // diagonal corners
      case RoomShape::U: pocket(k, 0.3, 0.6); break;
      case RoomShape::Complex:
        switch (r.uniform_int(0, 4)) {
          case 0: notch(k); notch(k + 1); notch(k + 2); break;  // 10 corners
          case 1: for (int i = 0; i < 4; ++i) notch(i); break;  // 12 (plus)
          case 2: pocket(k, 0.25, 0.45); notch(k + 2 + r.uniform_int(0, 1)); break;  // 10
          case 3: pocket(k, 0.25, 0.45); notch(k + 2); notch(k + 3); break;          // 12
          default: pocket(k, 0.25, 0.4); pocket(k + 2, 0.25, 0.4); break;            // 12 (H)
        }
        break;
    }
    s_.plan_world = make_manhattan_plan(w, d, c, e);
    extent_ = Vec2(w, d);
  }

  void draw_heights() {
    SplitMix64 r = stream(seed_, kHeights);
    s_.room_height = r.uniform(o_.room_height_min, o_.room_height_max);
    s_.camera_height = r.uniform(o_.camera_height_min, o_.camera_height_max);
  }

  void draw_camera() {
    SplitMix64 r = stream(seed_, kCamera);
    for (int i = 0; i < 100000; ++i) {
      const Vec2 p = uniform_vec2(r, Vec2::Zero(), extent_);
      if (geometry::contains_point(s_.plan_world, p) &&
          distance_to_boundary(s_.plan_world, p) >= o_.camera_wall_clearance) {
        s_.camera = p;
        return;
      }
    }
    throw Error(ErrorKind::InvalidArgument, "synthetic room " + std::to_string(seed_) +
                                                ": no camera position keeps camera_wall_clearance from the walls");
  }

  void draw_openings() {
    SplitMix64 r = stream(seed_, kOpenings);
    const double rh = s_.room_height;
    const int count = static_cast<int>(r.pick({0.2, 0.35, 0.3, 0.15}));
    std::vector<std::pair<Vec2, Vec2>> footprints;
    for (int i = 0; i < count; ++i) {
      const auto kind = static_cast<OpeningKind>(r.pick({0.4, 0.2, 0.2, 0.2}));
      for (int attempt = 0; attempt < 25; ++attempt) {
        double w, hb = 0.0, ht, depth, m0 = 0.0, m1 = 0.0, vb = 0.0, vt;
        switch (kind) {
          case OpeningKind::Doorway:
            w = r.uniform(0.8, 1.2);
            ht = std::min(r.uniform(1.95, 2.2), rh - 0.1);
            depth = r.uniform(1.2, 3.5);
            if (r.chance(0.5)) m0 = r.uniform(0.2, 1.5);
            if (r.chance(0.5)) m1 = r.uniform(0.2, 1.5);
            vt = std::max(ht, r.uniform(rh - 0.3, rh + 0.3));
            break;
          case OpeningKind::Passage:
            w = r.uniform(1.3, 2.8);
            ht = r.chance(0.5) ? rh : r.uniform(2.05, rh - 0.05);
            depth = r.uniform(1.5, 4.5);
            if (r.chance(0.6)) m0 = r.uniform(0.2, 2.0);
            if (r.chance(0.6)) m1 = r.uniform(0.2, 2.0);
            vt = std::max(ht, r.uniform(rh - 0.2, rh + 0.4));
            break;
          case OpeningKind::Alcove:
            w = r.uniform(0.8, 2.5);
            ht = r.chance(0.4) ? rh : r.uniform(1.8, rh - 0.1);
            depth = r.uniform(0.35, 1.2);
            vt = ht;
            break;
          default:  // Niche
            w = r.uniform(0.5, 1.6);
            hb = r.uniform(0.4, 1.2);
            ht = std::min(hb + r.uniform(0.5, 1.4), rh);
            if (rh - ht < 0.05) ht = rh;
            depth = r.uniform(0.25, 0.6);
            vb = hb;
            vt = ht;
            break;
        }
        const int k = pick_edge(r, w + 0.3);
        if (k < 0) break;
        const Edge e = edge_of(s_.plan_world, k);
        const double s0 = r.uniform(0.15, e.length - w - 0.15), s1 = s0 + w;
        if (!clear_of_openings(k, s0, s1, 0.2)) continue;
        Vec2 lo, hi;
        edge_rect(e, s0 - m0, s1 + m1, e.outward, depth, &lo, &hi);
        if (!rect_outside_plan(s_.plan_world, lo, hi)) continue;
        bool overlap = false;
        for (const auto& f : footprints) overlap = overlap || rects_overlap(lo, hi, f.first, f.second);
        if (overlap) continue;
        WallOpening o;
        o.kind = kind;
        o.edge = k;
        o.s0 = s0;
        o.s1 = s1;
        o.y_top = s_.camera_height - ht;
        o.y_bottom = s_.camera_height - hb;
        o.volume = box(lo, hi, vb, vt);
        o.wall_albedo = kind == OpeningKind::Doorway || kind == OpeningKind::Passage ? paint(r) : Vec3(-1, -1, -1);
        s_.openings.push_back(o);
        footprints.emplace_back(lo, hi);
        break;
      }
    }
  }

  // A point inside the plan at least `margin` from the walls.
  bool interior_point(SplitMix64& r, double margin, Vec2* p) const {
    for (int i = 0; i < 1000; ++i) {
      const Vec2 q = uniform_vec2(r, Vec2::Zero(), extent_);
      if (geometry::contains_point(s_.plan_world, q) && distance_to_boundary(s_.plan_world, q) >= margin) {
        *p = q;
        return true;
      }
    }
    return false;
  }

  void draw_structures() {
    SplitMix64 r = stream(seed_, kStructures);
    const double rh = s_.room_height;
    if (r.chance(0.15)) {  // a ceiling beam from wall to wall
      for (int attempt = 0; attempt < 10; ++attempt) {
        const int axis = r.uniform_int(0, 1);  // 0: runs along X, 1: along Z
        const double width = r.uniform(0.2, 0.4), drop = r.uniform(0.15, 0.35);
        Vec2 q;
        if (!interior_point(r, 0.5, &q)) break;
        // nearest walls on either side along the axis (edges across it)
        double lo_end = -INFINITY, hi_end = INFINITY;
        const int other = 1 - axis;
        for (size_t k = 0; k < s_.plan_world.size(); ++k) {
          const Vec2 a = s_.plan_world[k], b = s_.plan_world[(k + 1) % s_.plan_world.size()];
          if (a[axis] != b[axis]) continue;  // runs along the axis
          if (!(std::min(a[other], b[other]) < q[other] && q[other] < std::max(a[other], b[other]))) continue;
          if (a[axis] > q[axis]) hi_end = std::min(hi_end, a[axis]);
          if (a[axis] < q[axis]) lo_end = std::max(lo_end, a[axis]);
        }
        Vec2 lo = q, hi = q;
        lo[axis] = lo_end;
        hi[axis] = hi_end;
        lo[other] -= 0.5 * width;
        hi[other] += 0.5 * width;
        if (!std::isfinite(lo_end) || !std::isfinite(hi_end) || !rect_inside_plan(s_.plan_world, lo, hi)) continue;
        s_.structures.push_back({StructureKind::Beam, box(lo, hi, rh - drop, rh)});
        break;
      }
    }
    const int pilasters = r.chance(0.25) ? r.uniform_int(1, 2) : 0;
    for (int i = 0; i < pilasters; ++i) {
      for (int attempt = 0; attempt < 20; ++attempt) {
        const double width = r.uniform(0.25, 0.6), depth = r.uniform(0.1, 0.4);
        const int k = pick_edge(r, 1.0);
        if (k < 0) break;
        const Edge e = edge_of(s_.plan_world, k);
        const double s0 = r.uniform(0.0, e.length - width), s1 = s0 + width;
        Vec2 lo, hi;
        edge_rect(e, s0, s1, e.inward, depth, &lo, &hi);
        if (!clear_of_openings(k, s0, s1, 0.05) || !rect_inside_plan(s_.plan_world, lo, hi) ||
            distance_to_rect(s_.camera, lo, hi) < o_.camera_object_clearance)
          continue;
        const AxisBox b = box(lo, hi, 0.0, rh);
        bool overlap = false;
        for (const Structure& st : s_.structures) overlap = overlap || boxes_overlap(b, st.box);
        if (overlap) continue;
        s_.structures.push_back({StructureKind::Pilaster, b});
        break;
      }
    }
  }

  void draw_furniture() {
    SplitMix64 r = stream(seed_, kFurniture);
    const double rh = s_.room_height;
    const int count = r.uniform_int(0, std::max(0, o_.max_furniture));
    for (int i = 0; i < count; ++i) {
      const auto kind = static_cast<FurnitureKind>(r.pick({0.12, 0.12, 0.16, 0.12, 0.1, 0.1, 0.12, 0.08, 0.08}));
      for (int attempt = 0; attempt < 30; ++attempt) {
        double w, d, h;  // along the wall, away from it, height
        bool wall = true;
        switch (kind) {
          case FurnitureKind::Wardrobe: w = r.uniform(0.8, 2.0); d = r.uniform(0.5, 0.65); h = r.uniform(1.8, 2.3); break;
          case FurnitureKind::Shelf: w = r.uniform(0.6, 1.6); d = r.uniform(0.25, 0.4); h = r.uniform(1.0, 2.0); break;
          case FurnitureKind::Cabinet: w = r.uniform(0.6, 1.8); d = r.uniform(0.4, 0.6); h = r.uniform(0.7, 1.0); break;
          case FurnitureKind::Sofa:
            w = r.uniform(1.5, 2.4); d = r.uniform(0.8, 1.0); h = r.uniform(0.7, 0.9); wall = r.chance(0.7); break;
          case FurnitureKind::Bed: w = r.uniform(1.4, 2.0); d = r.uniform(1.9, 2.2); h = r.uniform(0.45, 0.65); break;
          case FurnitureKind::Desk: w = r.uniform(1.0, 1.6); d = r.uniform(0.55, 0.8); h = r.uniform(0.72, 0.78); break;
          case FurnitureKind::Table:
            w = r.uniform(0.8, 1.8); d = r.uniform(0.7, 1.1); h = r.uniform(0.72, 0.78); wall = false; break;
          case FurnitureKind::CoffeeTable:
            w = r.uniform(0.6, 1.2); d = r.uniform(0.4, 0.7); h = r.uniform(0.35, 0.5); wall = false; break;
          default: w = r.uniform(0.3, 0.6); d = r.uniform(0.3, 0.6); h = r.uniform(0.3, 0.6); wall = false; break;
        }
        h = std::min(h, rh - 0.05);
        Vec2 lo, hi;
        if (wall) {
          const int k = pick_edge(r, w + 0.1);
          if (k < 0) continue;
          const Edge e = edge_of(s_.plan_world, k);
          const double s0 = r.uniform(0.05, e.length - w - 0.05);
          if (!clear_of_openings(k, s0, s0 + w, 0.1)) continue;
          edge_rect(e, s0, s0 + w, e.inward, d, &lo, &hi);
        } else {
          if (r.chance(0.5)) std::swap(w, d);
          const Vec2 c = uniform_vec2(r, Vec2::Zero(), extent_);
          lo = c - 0.5 * Vec2(w, d);
          hi = c + 0.5 * Vec2(w, d);
        }
        if (!rect_inside_plan(s_.plan_world, lo, hi) ||
            distance_to_rect(s_.camera, lo, hi) < o_.camera_object_clearance)
          continue;
        const AxisBox b = box(lo, hi, 0.0, h);
        bool overlap = false;
        for (const Structure& st : s_.structures) overlap = overlap || boxes_overlap(b, st.box);
        for (const Furniture& f : s_.furniture) overlap = overlap || boxes_overlap(b, f.box);
        if (overlap) continue;
        Furniture f;
        f.kind = kind;
        f.box = b;
        const bool fabric = kind == FurnitureKind::Sofa || kind == FurnitureKind::Bed;
        f.wood_grain = !fabric && r.chance(0.6);
        f.albedo = f.wood_grain ? wood_tone(r) : muted(r);
        f.pattern_seed = static_cast<uint32_t>(r.next() >> 32);
        s_.furniture.push_back(f);
        break;
      }
    }
  }

  void draw_materials() {
    SplitMix64 r = stream(seed_, kMaterials);
    Materials& m = s_.materials;
    m.floor_style = static_cast<FloorStyle>(r.pick({0.5, 0.25, 0.25}));
    switch (m.floor_style) {
      case FloorStyle::Wood:
        m.floor_albedo = wood_tone(r);
        m.planks_along_x = r.chance(0.5);
        m.plank_width = r.uniform(0.09, 0.22);
        m.plank_length = r.uniform(0.9, 2.0);
        break;
      case FloorStyle::Tile: {
        const double v = r.uniform(0.45, 0.85);
        m.floor_albedo = jitter(r, Vec3(v, v, v), 0.93, 1.05);
        m.tile_size = r.uniform(0.25, 0.7);
        m.grout_albedo = m.floor_albedo * r.uniform(0.45, 0.7);
        break;
      }
      case FloorStyle::Carpet: m.floor_albedo = muted(r); break;
    }
    m.wall_albedo = paint(r);
    m.wall_stripes = r.chance(0.2);
    m.stripe_albedo = jitter(r, m.wall_albedo, 0.8, 0.95);
    m.stripe_width = r.uniform(0.05, 0.3);
    const double c = r.uniform(0.82, 0.95);
    const double b = r.uniform(0.95, 1.0);  // drawn before g: see draw order in synth_rng.h
    m.ceiling_albedo = Vec3(c, c * r.uniform(0.98, 1.0), c * b);
    if (r.chance(0.7)) {
      m.baseboard_height = r.uniform(0.06, 0.14);
      const double v = r.uniform(0.8, 0.92);
      m.baseboard_albedo = r.chance(0.6) ? Vec3(v, v, v * 0.97) : Vec3(m.floor_albedo * 0.8);
    }
    m.texture_seed = static_cast<uint32_t>(r.next() >> 32);
    for (WallOpening& o : s_.openings)
      if (o.wall_albedo.x() < 0.0) o.wall_albedo = m.wall_albedo;  // recesses share the room's paint
  }

  void draw_light() {
    SplitMix64 r = stream(seed_, kLight);
    Lighting& l = s_.light;
    const double elevation = r.uniform(35.0, 75.0) * geometry::kPi / 180.0;
    const double azimuth = r.uniform(-geometry::kPi, geometry::kPi);
    l.to_light = Vec3(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation),
                      std::cos(elevation) * std::cos(azimuth));
    l.ambient = r.uniform(0.35, 0.55);
    l.diffuse = r.uniform(0.45, 0.7);
    l.fill = r.uniform(0.08, 0.2);
    l.exposure = r.uniform(0.8, 1.15);
  }

  uint64_t seed_;
  const RoomGeneratorOptions& o_;
  SynthScene s_;
  Vec2 extent_{0.0, 0.0};
};

void check_options(const RoomGeneratorOptions& o) {
  auto bad = [](const std::string& what) { throw Error(ErrorKind::InvalidArgument, "room generator: " + what); };
  if (!(o.room_height_min <= o.room_height_max) || !(o.camera_height_min <= o.camera_height_max))
    bad("a height range has min > max");
  if (!(o.room_height_min >= 2.0)) bad("room_height_min must be >= 2.0 m (doorways need the room)");
  if (!(o.camera_height_min > 0.0) || !(o.camera_height_max < o.room_height_min))
    bad("camera heights must lie in (0, room_height_min)");
  if (!(o.camera_wall_clearance >= 0.0) || !(o.camera_object_clearance >= 0.0)) bad("clearances must be >= 0");
  double total = 0.0;
  for (double w : o.shape_weights) {
    if (!(w >= 0.0)) bad("shape weights must be >= 0");
    total += w;
  }
  if (!(total > 0.0)) bad("at least one shape weight must be > 0");
}

}  // namespace

const char* generator_version(SynthStyle style) {
  return style == SynthStyle::Plain ? kSynthGeneratorVersion : kSynthRealisticGeneratorVersion;
}

SynthScene generate_room(uint64_t seed, const RoomGeneratorOptions& options) {
  check_options(options);
  SynthScene s = Generator(seed, options).run();
  if (options.style == SynthStyle::Realistic) dress_room(s, seed);
  return s;
}

}  // namespace pagc::synth
