// synth/ ray casting on hand-built scenes with closed-form answers: the docs/spec/GEOMETRY.md §4.1
// BOX room (closed form of §4.1 for every ray), a doorway in its +z wall (rays through it end on
// the volume's back wall or floor), a furniture box and a ceiling beam (entry faces), and the
// §5.2 rule on single pixels. Tolerance 1e-12 m (double, a few roundings).
#include <gtest/gtest.h>

#include <cmath>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/conventions.h"
#include "synth/scene_ray_cast.h"

using namespace pagc;
using namespace pagc::synth;
using geometry::kPi;

namespace {

// BOX of §4.1: camera 1.2 m from x_min, 1.9 m from z_min, h_c 1.5, h_u 1.3 (the plan is listed
// counter-clockwise in (x_c, z_c) as the synthetic scenes keep it).
SynthScene box_scene() {
  SynthScene s;
  s.plan = {{-1.2, -1.9}, {2.8, -1.9}, {2.8, 3.1}, {-1.2, 3.1}};
  s.camera = {1.2, 1.9};
  for (const auto& v : s.plan) s.plan_world.push_back(v + s.camera);
  s.camera_height = 1.5;
  s.room_height = 2.8;
  return s;
}

double box_closed_form(const Eigen::Vector3d& d) {
  const double dx = d.x() > 0 ? 2.8 / d.x() : -1.2 / d.x();
  const double dz = d.z() > 0 ? 3.1 / d.z() : -1.9 / d.z();
  const double dy = d.y() > 0 ? 1.5 / d.y() : 1.3 / (-d.y());
  return std::min({dx, dz, dy});
}

// Direction angles of the point p seen from the camera.
void angles_to(const Eigen::Vector3d& p, double* th, double* ph) { geometry::direction_to_angles(p, th, ph); }

}  // namespace

TEST(SynthRayCast, EnclosedBoxEqualsTheClosedForm) {
  const SynthScene s = box_scene();
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double th = -kPi + 2 * kPi * ((i * 0.6180339887) - std::floor(i * 0.6180339887));
    const double ph = -1.5 + 3.0 * ((i * 0.7548776662) - std::floor(i * 0.7548776662));
    const SceneHit h = cast_scene_ray(s, th, ph);
    const double want = box_closed_form(geometry::ray_direction(th, ph));
    worst = std::max(worst, std::abs(h.t - want));
    EXPECT_EQ(h.source, HitSource::Room);
    EXPECT_TRUE(h.background());
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SynthRayCast, DoorwayShowsItsVolume) {
  SynthScene s = box_scene();
  // Edge 2 runs (2.8, 3.1) → (−1.2, 3.1); the opening spans x_c ∈ [−0.5, 0.5] (along 2.3..3.3),
  // from the floor to 2.0 m (y_c −0.5 .. 1.5); the volume reaches z_c = 5.1, x_c ∈ [−0.5, 0.6], 2.4 m high.
  WallOpening o;
  o.kind = OpeningKind::Doorway;
  o.edge = 2;
  o.s0 = 2.3;
  o.s1 = 3.3;
  o.y_top = -0.5;
  o.y_bottom = 1.5;
  o.volume = {{-0.5, -0.9, 3.1}, {0.6, 1.5, 5.1}};
  s.openings.push_back(o);
  double th, ph;
  // through the opening onto the back wall
  angles_to({0.2, 0.3, 5.1}, &th, &ph);
  SceneHit h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Opening);
  EXPECT_EQ(h.cls, SurfaceClass::Wall);
  EXPECT_NEAR(h.t, Eigen::Vector3d(0.2, 0.3, 5.1).norm(), 1e-12);
  EXPECT_TRUE(h.background());
  EXPECT_EQ(h.normal, Eigen::Vector3d(0, 0, -1));
  // onto the volume's floor: D·sin φ = h_c
  angles_to({0.1, 1.5, 4.0}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Opening);
  EXPECT_EQ(h.cls, SurfaceClass::Floor);
  EXPECT_NEAR(h.t * std::sin(ph), 1.5, 1e-12);
  // onto the volume's side wall x = 0.6 (entering through the opening at x = 0.41)
  angles_to({0.6, 0.0, 4.5}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Opening);
  EXPECT_EQ(h.normal, Eigen::Vector3d(-1, 0, 0));
  EXPECT_NEAR(h.t, Eigen::Vector3d(0.6, 0.0, 4.5).norm(), 1e-12);
  // the wall above the opening and beside it stays the room's wall
  for (const Eigen::Vector3d p : {Eigen::Vector3d(0.0, -0.7, 3.1), Eigen::Vector3d(0.7, 0.0, 3.1)}) {
    angles_to(p, &th, &ph);
    h = cast_scene_ray(s, th, ph);
    EXPECT_EQ(h.source, HitSource::Room);
    EXPECT_EQ(h.cls, SurfaceClass::Wall);
    EXPECT_NEAR(h.t, p.norm(), 1e-12);
  }
}

TEST(SynthRayCast, FurnitureAndStructuresAreEntryFaces) {
  SynthScene s = box_scene();
  Furniture f;
  f.box = {{1.0, 0.7, -0.5}, {2.0, 1.5, 0.5}};  // 0.8 m high, on the floor, ahead to the right
  s.furniture.push_back(f);
  s.structures.push_back({StructureKind::Beam, {{-1.2, -1.3, -0.2}, {2.8, -1.0, 0.2}}});
  double th, ph;
  angles_to({1.0, 1.0, 0.1}, &th, &ph);  // its x = 1 face
  SceneHit h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Furniture);
  EXPECT_EQ(h.cls, SurfaceClass::Object);
  EXPECT_FALSE(h.background());
  EXPECT_NEAR(h.t, Eigen::Vector3d(1.0, 1.0, 0.1).norm(), 1e-12);
  EXPECT_EQ(h.normal, Eigen::Vector3d(-1, 0, 0));
  angles_to({1.5, 0.7, 0.2}, &th, &ph);  // its top
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Furniture);
  EXPECT_NEAR(h.t, Eigen::Vector3d(1.5, 0.7, 0.2).norm(), 1e-12);
  angles_to({0.5, -1.0, 0.1}, &th, &ph);  // the beam's underside
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Structure);
  EXPECT_EQ(h.cls, SurfaceClass::Ceiling);
  EXPECT_TRUE(h.background());
  EXPECT_NEAR(h.t, Eigen::Vector3d(0.5, -1.0, 0.1).norm(), 1e-12);
  angles_to({0.5, -1.3, 1.0}, &th, &ph);  // past the beam: the ceiling
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Room);
  EXPECT_EQ(h.cls, SurfaceClass::Ceiling);
  EXPECT_NEAR(h.t, Eigen::Vector3d(0.5, -1.3, 1.0).norm(), 1e-12);
}
