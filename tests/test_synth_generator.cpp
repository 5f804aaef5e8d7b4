// synth/ room generator (docs/SYNTH.md): the RNG is SplitMix64 bit for bit, the same seed
// gives the same room, a few seeds are pinned (a change to the draws must bump
// kSynthGeneratorVersion and these fingerprints), and over 3000 seeds every room satisfies the
// distributions' contract: Manhattan simple plan with 4..12 corners matching its type, ceiling
// 2.3..3.2 m, camera 1.2..1.8 m strictly inside with 0.3 m to the walls, furniture inside the plan
// on the floor and clear of the camera, opening volumes outside the plan and disjoint, openings
// within their wall, structures inside. Type frequencies within 4.5σ of the weights. The plan
// helpers' rectangle tests are checked on hand-made cases (touching a wall is inside/outside).
// pagc-sanitize: room generator; built with clang there, so the pinned seeds also check that
// the draws do not depend on the compiler (synth/synth_rng.h, "Draw order")
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "base/error.h"
#include "panorama/geometry/polygon_intersection.h"
#include "synth/manhattan_plan.h"
#include "synth/room_generator.h"
#include "synth/synth_rng.h"

using namespace pagc;
using namespace pagc::synth;

namespace {

// Every drawn quantity of a scene except the light direction (which goes through libm's
// sin/cos), as the bit patterns of the doubles: two scenes are equal iff their fingerprints are.
std::string fingerprint(const SynthScene& s) {
  std::string f;
  auto num = [&](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    f += std::to_string(bits) + ",";
  };
  auto v3 = [&](const Eigen::Vector3d& v) { num(v.x()); num(v.y()); num(v.z()); };
  auto box = [&](const AxisBox& b) { v3(b.lo); v3(b.hi); };
  f += std::string(to_string(s.shape)) + ":";
  for (const auto& v : s.plan_world) { num(v.x()); num(v.y()); }
  num(s.camera.x()); num(s.camera.y()); num(s.camera_height); num(s.room_height);
  for (const auto& o : s.openings) {
    f += std::string(to_string(o.kind)) + std::to_string(o.edge) + ":";
    num(o.s0); num(o.s1); num(o.y_top); num(o.y_bottom); box(o.volume); v3(o.wall_albedo);
  }
  for (const auto& st : s.structures) { f += to_string(st.kind); box(st.box); }
  for (const auto& fu : s.furniture) {
    f += to_string(fu.kind);
    box(fu.box);
    v3(fu.albedo);
    f += std::to_string(fu.wood_grain) + std::to_string(fu.pattern_seed);
  }
  const Materials& m = s.materials;
  f += to_string(m.floor_style);
  v3(m.floor_albedo); v3(m.wall_albedo); v3(m.ceiling_albedo); num(m.plank_width); num(m.tile_size);
  num(m.baseboard_height);
  f += std::to_string(m.texture_seed);
  num(s.light.ambient); num(s.light.diffuse); num(s.light.exposure);
  return f;
}

// The plain fingerprint plus every element the realistic style adds (pagc-synth/2).
std::string realistic_fingerprint(const SynthScene& s) {
  std::string f = fingerprint(s) + "|";
  auto num = [&](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    f += std::to_string(bits) + ",";
  };
  auto v3 = [&](const Eigen::Vector3d& v) { num(v.x()); num(v.y()); num(v.z()); };
  auto rect = [&](const WallRect& r) { f += std::to_string(r.edge) + ":"; num(r.s0); num(r.s1); num(r.y_top); num(r.y_bottom); };
  for (const Window& w : s.windows) {
    rect(w.rect); num(w.frame_width); f += std::to_string(w.mullions) + std::to_string(w.transom);
    v3(w.frame_albedo); num(w.blind_drop); f += std::to_string(w.view_seed);
  }
  for (const ClosedDoor& d : s.doors) { rect(d.rect); num(d.frame_width); v3(d.leaf_albedo); f += std::to_string(d.wood); }
  for (const WallArt& a : s.art) { rect(a.rect); num(a.frame_width); f += std::to_string(a.pattern_seed); }
  for (const AreaLight& l : s.lights) { f += to_string(l.kind); v3(l.centre); v3(l.half_u); v3(l.half_v); v3(l.normal); v3(l.radiance); }
  for (const Prop& p : s.props) {
    f += to_string(p.kind) + std::to_string(static_cast<int>(p.shape));
    v3(p.box.lo); v3(p.box.hi); v3(p.albedo); num(p.gloss); num(p.emission); f += std::to_string(p.pattern_seed);
  }
  for (const Furniture& fu : s.furniture) f += std::to_string(fu.on_legs);
  for (const Rug& g : s.rugs) { num(g.lo.x()); num(g.lo.y()); num(g.hi.x()); num(g.hi.y()); v3(g.albedo); }
  const RealisticLook& l = s.look;
  f += to_string(l.wall_finish);
  num(l.dirt); num(l.floor_gloss); num(l.ambient); num(l.exposure_bias); v3(l.sky_radiance); v3(l.lamp_radiance);
  f += std::to_string(l.lamps_on);
  num(l.sun_irradiance);  // (to_sun goes through sin/cos, like the plain light direction)
  return f;
}

RoomGeneratorOptions plain() {
  RoomGeneratorOptions o;
  o.style = SynthStyle::Plain;
  return o;
}
RoomGeneratorOptions realistic() {
  RoomGeneratorOptions o;
  o.style = SynthStyle::Realistic;
  return o;
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

int expected_corners_min(RoomShape s) {
  switch (s) {
    case RoomShape::Box: return 4;
    case RoomShape::L: return 6;
    case RoomShape::T: case RoomShape::U: case RoomShape::S: return 8;
    case RoomShape::Complex: return 10;
  }
  return 0;
}

}  // namespace

TEST(SynthRng, SplitMix64ReferenceSequence) {
  // Reference values of SplitMix64 from state 0 (prng.di.unimi.it/splitmix64.c).
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
  SplitMix64 u(12345);
  for (int i = 0; i < 10000; ++i) {
    const double v = u.uniform();
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    const int k = u.uniform_int(-3, 4);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 4);
  }
}

TEST(SynthGenerator, SameSeedSameRoomDifferentSeedsDiffer) {
  for (uint64_t seed : {0ULL, 1ULL, 77ULL, 123456789ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    const SynthScene a = generate_room(seed), b = generate_room(seed);
    EXPECT_EQ(fingerprint(a), fingerprint(b)) << "seed " << seed;
    EXPECT_EQ(a.light.to_light, b.light.to_light);
  }
  std::map<std::string, uint64_t> seen;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const std::string f = fingerprint(generate_room(seed));
    const auto [it, fresh] = seen.emplace(f, seed);
    EXPECT_TRUE(fresh) << "seeds " << it->second << " and " << seed << " gave the same room";
  }
}

TEST(SynthGenerator, PinnedSeedsOfThisGeneratorVersion) {
  // If this fails after an intended change of the generator, bump kSynthGeneratorVersion and
  // update the values (printed below); an unintended change breaks the seed contract.
  // The plain style is pagc-synth/1 unchanged.
  ASSERT_STREQ(kSynthGeneratorVersion, "pagc-synth/1");
  ASSERT_STREQ(generator_version(SynthStyle::Plain), "pagc-synth/1");
  const std::vector<std::pair<uint64_t, uint64_t>> pinned = {
      {0, 0xfda843445f761209ULL}, {1, 0x1ee88c2f46c675c3ULL}, {2, 0xbb41970ddea72465ULL}, {1000, 0x98d93977ff5628faULL}};
  for (const auto& [seed, digest] : pinned) {
    const SynthScene s = generate_room(seed, plain());
    EXPECT_EQ(s.style, SynthStyle::Plain);
    EXPECT_EQ(fingerprint(s), fingerprint(generate_room(seed)));  // the library's default is plain
    EXPECT_TRUE(s.lights.empty() && s.windows.empty() && s.props.empty() && s.rugs.empty());
    const uint64_t got = fnv1a(fingerprint(s));
    std::printf("seed %llu: %s, %zu corners, digest 0x%016llxULL\n", static_cast<unsigned long long>(seed),
                to_string(s.shape), s.plan.size(), static_cast<unsigned long long>(got));
    EXPECT_EQ(got, digest) << "seed " << seed;
  }
}

TEST(SynthGenerator, PinnedSeedsOfTheRealisticStyle) {
  // pagc-synth/2: the plain room's draws are untouched (its fingerprint is the plain one) and the
  // added stages are pinned here; a change to them bumps kSynthRealisticGeneratorVersion.
  ASSERT_STREQ(kSynthRealisticGeneratorVersion, "pagc-synth/2");
  ASSERT_STREQ(generator_version(SynthStyle::Realistic), "pagc-synth/2");
  const std::vector<std::pair<uint64_t, uint64_t>> pinned = {
      {0, 0xb4dd258474e82a26ULL}, {1, 0x70712ae6b6cf6a4bULL}, {2, 0x2f8678e954fb4473ULL}, {1000, 0xf1cda9d780c13a01ULL}};
  for (const auto& [seed, digest] : pinned) {
    const SynthScene s = generate_room(seed, realistic());
    EXPECT_EQ(s.style, SynthStyle::Realistic);
    EXPECT_EQ(fingerprint(s), fingerprint(generate_room(seed, plain())));
    EXPECT_EQ(realistic_fingerprint(s), realistic_fingerprint(generate_room(seed, realistic())));
    const uint64_t got = fnv1a(realistic_fingerprint(s));
    std::printf("seed %llu: %zu lights, %zu windows, %zu doors, %zu props, digest 0x%016llxULL\n",
                static_cast<unsigned long long>(seed), s.lights.size(), s.windows.size(), s.doors.size(),
                s.props.size(), static_cast<unsigned long long>(got));
    EXPECT_EQ(got, digest) << "seed " << seed;
  }
}

TEST(SynthGenerator, RealisticElementsOver1000Seeds) {
  // Lamps in the ceiling inside the plan; window lights on their window; floor lamps' lights in the room; windows, doors and art
  // inside their wall, in the room's height and disjoint on a wall; props inside the plan, below
  // the ceiling, above the floor, clear of the camera (0.3 m) and of furniture; rugs inside.
  int windows = 0, doors = 0, art = 0, props = 0, rugs = 0, lamps = 0, leaves = 0, plants = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t seed = 7919ULL * i + 3;
    const SynthScene s = generate_room(seed, realistic());
    SCOPED_TRACE("seed " + std::to_string(seed));
    const int nc = static_cast<int>(s.plan.size());
    const double h_c = s.camera_height, h_u = s.ceiling_distance();
    auto wall_rect_ok = [&](const WallRect& r) {
      const double len = (s.plan[(r.edge + 1) % nc] - s.plan[r.edge]).norm();
      ASSERT_GE(r.s0, 0.0);
      ASSERT_LE(r.s1, len);
      ASSERT_LT(r.s0, r.s1);
      ASSERT_GE(r.y_top, -h_u);
      ASSERT_LE(r.y_bottom, h_c + 1e-12);
      ASSERT_LT(r.y_top, r.y_bottom);
    };
    for (const Window& w : s.windows) wall_rect_ok(w.rect);
    for (const ClosedDoor& d : s.doors) {
      wall_rect_ok(d.rect);
      ASSERT_NEAR(d.rect.y_bottom, h_c, 1e-12);  // from the floor
    }
    for (const WallArt& a : s.art) wall_rect_ok(a.rect);
    std::vector<WallRect> on_walls;
    for (const Window& w : s.windows) on_walls.push_back(w.rect);
    for (const ClosedDoor& d : s.doors) on_walls.push_back(d.rect);
    for (const WallArt& a : s.art) on_walls.push_back(a.rect);
    for (size_t a = 0; a < on_walls.size(); ++a)
      for (size_t b = 0; b < a; ++b) {
        const WallRect &p = on_walls[a], &q = on_walls[b];
        ASSERT_FALSE(p.edge == q.edge && p.s0 < q.s1 && q.s0 < p.s1 && p.y_top < q.y_bottom && q.y_top < p.y_bottom);
      }
    int window_lights = 0;
    for (const AreaLight& l : s.lights) {
      if (l.kind == LightKind::FloorLamp || l.kind == LightKind::TableLamp || l.kind == LightKind::Pendant) {
        ASSERT_GT(l.centre.y(), -h_u);
        ASSERT_LT(l.centre.y(), h_c);
        continue;
      }
      if (l.kind == LightKind::Window) {
        ++window_lights;
        ASSERT_LT(l.window, static_cast<int>(s.windows.size()));
        continue;
      }
      ++lamps;
      ASSERT_EQ(l.centre.y(), -h_u);
      ASSERT_TRUE(geometry::contains_point(s.plan, {l.centre.x(), l.centre.z()}));
    }
    ASSERT_EQ(window_lights, static_cast<int>(s.windows.size()));
    ASSERT_GE(static_cast<int>(s.lights.size()) - window_lights, 1);  // every room has a lamp
    for (const Prop& p : s.props) {
      const Eigen::Vector2d lo(p.box.lo.x(), p.box.lo.z()), hi(p.box.hi.x(), p.box.hi.z());
      ASSERT_TRUE(rect_inside_plan(s.plan, lo, hi)) << to_string(p.kind);
      ASSERT_GE(p.box.lo.y(), -h_u);
      ASSERT_LE(p.box.hi.y(), h_c);
      ASSERT_GE(distance_to_rect({0.0, 0.0}, lo, hi), 0.3 - 1e-12) << to_string(p.kind);
      for (const Furniture& f : s.furniture) {
        bool overlap = true;
        for (int k = 0; k < 3; ++k) overlap = overlap && p.box.lo[k] < f.box.hi[k] && f.box.lo[k] < p.box.hi[k];
        ASSERT_FALSE(overlap) << to_string(p.kind);
      }
      if (p.shape == PropShape::Cylinder) ASSERT_NEAR(p.box.hi.x() - p.box.lo.x(), p.box.hi.z() - p.box.lo.z(), 1e-12);
      leaves += p.kind == PropKind::DoorLeaf;
      plants += p.kind == PropKind::PlantPot;
    }
    for (const Rug& g : s.rugs) ASSERT_TRUE(rect_inside_plan(s.plan, g.lo, g.hi));
    windows += static_cast<int>(s.windows.size());
    doors += static_cast<int>(s.doors.size());
    art += static_cast<int>(s.art.size());
    props += static_cast<int>(s.props.size());
    rugs += static_cast<int>(s.rugs.size());
  }
  std::printf("per room: windows %.2f, closed doors %.2f, wall art %.2f, lamps %.2f, props %.2f (open door leaves "
              "%.2f, plants %.2f), rugs %.2f\n",
              windows / 1e3, doors / 1e3, art / 1e3, lamps / 1e3, props / 1e3, leaves / 1e3, plants / 1e3, rugs / 1e3);
  EXPECT_GT(windows, 1000);
  EXPECT_GT(doors, 300);
  EXPECT_GT(art, 500);
  EXPECT_GT(leaves, 100);
  EXPECT_GT(plants, 300);
  EXPECT_GT(rugs, 200);
}

TEST(SynthGenerator, DistributionsAndInvariantsOver3000Seeds) {
  const RoomGeneratorOptions opt = plain();
  const int n = 3000;
  std::map<RoomShape, int> shapes;
  std::map<int, int> corners;
  std::map<OpeningKind, int> openings;
  int furniture = 0, beams = 0, pilasters = 0;
  double hc_min = 1e9, hc_max = -1e9, rh_min = 1e9, rh_max = -1e9, clearance_min = 1e9;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    const uint64_t seed = 1000003ULL * i + 17;
    const SynthScene s = generate_room(seed, opt);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ++shapes[s.shape];
    const int nc = static_cast<int>(s.plan.size());
    ++corners[nc];
    ASSERT_GE(nc, 4);
    ASSERT_LE(nc, 12);
    ASSERT_GE(nc, expected_corners_min(s.shape));
    ASSERT_LE(nc, s.shape == RoomShape::Complex ? 12 : expected_corners_min(s.shape));
    ASSERT_TRUE(is_manhattan(s.plan_world));
    ASSERT_TRUE(is_manhattan(s.plan));
    ASSERT_TRUE(geometry::is_simple_polygon(s.plan));
    ASSERT_GT(geometry::signed_area(s.plan_world), 0.0);
    for (size_t k = 0; k < s.plan.size(); ++k) ASSERT_EQ(s.plan[k], s.plan_world[k] - s.camera);
    // heights
    ASSERT_GE(s.room_height, 2.3);
    ASSERT_LT(s.room_height, 3.2);
    ASSERT_GE(s.camera_height, 1.2);
    ASSERT_LT(s.camera_height, 1.8);
    hc_min = std::min(hc_min, s.camera_height);
    hc_max = std::max(hc_max, s.camera_height);
    rh_min = std::min(rh_min, s.room_height);
    rh_max = std::max(rh_max, s.room_height);
    // camera strictly inside, clear of the walls
    ASSERT_TRUE(geometry::contains_origin(s.plan));
    const double clear = distance_to_boundary(s.plan, {0.0, 0.0});
    ASSERT_GE(clear, opt.camera_wall_clearance);
    clearance_min = std::min(clearance_min, clear);
    // openings: within their wall, volume outside the plan, disjoint, vertical range in the room
    for (size_t a = 0; a < s.openings.size(); ++a) {
      const WallOpening& o = s.openings[a];
      ++openings[o.kind];
      const Eigen::Vector2d e = s.plan[(o.edge + 1) % nc] - s.plan[o.edge];
      ASSERT_GE(o.s0, 0.15 - 1e-12);
      ASSERT_LE(o.s1, e.norm() - 0.15 + 1e-12);
      ASSERT_LT(o.y_top, o.y_bottom);
      ASSERT_GE(o.y_top, -s.ceiling_distance() - 1e-12);
      ASSERT_LE(o.y_bottom, s.camera_height + 1e-12);
      ASSERT_LE(o.volume.lo.y(), o.y_top);
      ASSERT_GE(o.volume.hi.y(), o.y_bottom);
      const Eigen::Vector2d lo(o.volume.lo.x(), o.volume.lo.z()), hi(o.volume.hi.x(), o.volume.hi.z());
      ASSERT_TRUE(rect_outside_plan(s.plan, lo, hi));
      for (size_t b = 0; b < a; ++b) {
        const AxisBox& v = s.openings[b].volume;
        ASSERT_FALSE(rects_overlap(lo, hi, {v.lo.x(), v.lo.z()}, {v.hi.x(), v.hi.z()}));
      }
    }
    for (const Structure& st : s.structures) {
      (st.kind == StructureKind::Beam ? beams : pilasters)++;
      ASSERT_TRUE(rect_inside_plan(s.plan, {st.box.lo.x(), st.box.lo.z()}, {st.box.hi.x(), st.box.hi.z()}));
      ASSERT_GE(st.box.lo.y(), -s.ceiling_distance());
      ASSERT_LE(st.box.hi.y(), s.camera_height);
      if (st.kind == StructureKind::Beam) {  // hangs from the ceiling, ≥ 0.15 m above the camera (y down)
        ASSERT_EQ(st.box.lo.y(), -s.ceiling_distance());
        ASSERT_LE(st.box.hi.y(), -0.15 + 1e-12);
      }
    }
    for (const Furniture& f : s.furniture) {
      ++furniture;
      const Eigen::Vector2d lo(f.box.lo.x(), f.box.lo.z()), hi(f.box.hi.x(), f.box.hi.z());
      ASSERT_TRUE(rect_inside_plan(s.plan, lo, hi));
      ASSERT_EQ(f.box.hi.y(), s.camera_height);  // stands on the floor
      ASSERT_GT(f.box.lo.y(), -s.ceiling_distance());
      ASSERT_GE(distance_to_rect({0.0, 0.0}, lo, hi), opt.camera_object_clearance);
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // type frequencies: binomial, 4.5σ
  double wsum = 0.0;
  for (double w : opt.shape_weights) wsum += w;
  for (int k = 0; k < 6; ++k) {
    const double p = opt.shape_weights[k] / wsum;
    const int got = shapes[static_cast<RoomShape>(k)];
    std::printf("%-8s %5.3f (weight %5.3f)\n", to_string(static_cast<RoomShape>(k)), got / double(n), p);
    EXPECT_NEAR(got, n * p, 4.5 * std::sqrt(n * p * (1 - p))) << to_string(static_cast<RoomShape>(k));
  }
  for (const auto& [c, k] : corners) std::printf("%2d corners: %5.3f\n", c, k / double(n));
  for (const auto& [o, k] : openings) std::printf("%-8s openings per room %5.3f\n", to_string(o), k / double(n));
  std::printf("furniture per room %.2f, beams %.3f, pilasters %.3f per room\n", furniture / double(n), beams / double(n),
              pilasters / double(n));
  std::printf("camera height [%.4f, %.4f], room height [%.4f, %.4f], min wall clearance %.4f m\n", hc_min, hc_max,
              rh_min, rh_max, clearance_min);
  std::printf("generation %.3f ms per room\n", ms / n);
  EXPECT_EQ(corners.size(), 5u);  // 4, 6, 8, 10, 12 all occur
  EXPECT_LT(hc_min, 1.21);
  EXPECT_GT(hc_max, 1.79);
  EXPECT_LT(rh_min, 2.31);
  EXPECT_GT(rh_max, 3.19);
  for (int k = 0; k < 4; ++k) EXPECT_GT(openings[static_cast<OpeningKind>(k)], n / 20);
  EXPECT_GT(furniture, n);
  EXPECT_GT(beams, n / 20);
  EXPECT_GT(pilasters, n / 20);
}

TEST(SynthGenerator, BadOptionsThrowOneLine) {
  RoomGeneratorOptions o;
  o.camera_height_max = 2.5;  // above the lowest ceiling
  EXPECT_THROW(generate_room(0, o), Error);
  o = {};
  o.room_height_min = 3.5;  // min > max
  EXPECT_THROW(generate_room(0, o), Error);
  o = {};
  o.shape_weights = {0, 0, 0, 0, 0, 0};
  EXPECT_THROW(generate_room(0, o), Error);
  o = {};
  o.shape_weights = {0, 0, 0, 0, 0, 1};
  for (uint64_t s = 0; s < 50; ++s) EXPECT_EQ(generate_room(s, o).shape, RoomShape::Complex);
}

TEST(SynthGenerator, StagesAreIndependentStreams) {
  // Turning furniture off leaves the room, openings and materials of a seed unchanged.
  RoomGeneratorOptions o;
  o.furniture = false;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SynthScene a = generate_room(seed), b = generate_room(seed, o);
    EXPECT_TRUE(b.furniture.empty());
    EXPECT_EQ(a.plan_world, b.plan_world);
    EXPECT_EQ(a.camera, b.camera);
    EXPECT_EQ(a.openings.size(), b.openings.size());
    EXPECT_EQ(a.materials.wall_albedo, b.materials.wall_albedo);
  }
}

TEST(SynthManhattanPlan, RectangleTestsAllowTouching) {
  const geometry::FloorPlan sq = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  EXPECT_TRUE(rect_inside_plan(sq, {0, 0}, {1, 1}));      // in a corner, touching two walls
  EXPECT_TRUE(rect_inside_plan(sq, {0, 0}, {4, 3}));      // the whole room
  EXPECT_FALSE(rect_inside_plan(sq, {3.5, 1}, {4.5, 2})); // through a wall
  EXPECT_TRUE(rect_outside_plan(sq, {4, 1}, {5, 2}));     // against the outside of a wall
  EXPECT_FALSE(rect_outside_plan(sq, {3.9, 1}, {5, 2}));
  EXPECT_TRUE(rect_outside_plan(sq, {-2, -2}, {-1, 5}));
  // L room: a rectangle across the reflex corner's notch is not inside
  const geometry::FloorPlan l = make_manhattan_plan(6, 6, {CornerNotch{}, CornerNotch{}, CornerNotch{true, 3, 3}, CornerNotch{}},
                                                    {EdgeNotch{}, EdgeNotch{}, EdgeNotch{}, EdgeNotch{}});
  EXPECT_EQ(l.size(), 6u);
  EXPECT_TRUE(is_manhattan(l));
  EXPECT_FALSE(rect_inside_plan(l, {2, 2}, {4, 4}));
  EXPECT_TRUE(rect_inside_plan(l, {0, 0}, {6, 3}));
  EXPECT_TRUE(rect_outside_plan(l, {3, 3}, {6, 6}));  // the notch itself
  EXPECT_NEAR(distance_to_boundary(l, {1, 1}), 1.0, 1e-15);
  EXPECT_NEAR(distance_to_rect({0, 0}, {3, 4}, {5, 6}), 5.0, 1e-15);
  // overlapping notches are refused
  EXPECT_THROW(make_manhattan_plan(4, 4, {CornerNotch{true, 3, 3}, CornerNotch{true, 3, 3}, CornerNotch{}, CornerNotch{}},
                                   {EdgeNotch{}, EdgeNotch{}, EdgeNotch{}, EdgeNotch{}}),
               Error);
}
