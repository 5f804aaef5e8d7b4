// synth/ ray casting on hand-built scenes with closed-form answers: the docs/spec/GEOMETRY.md §4.1
// BOX room (closed form of §4.1 for every ray), a doorway in its +z wall (rays through it end on
// the volume's back wall or floor), a furniture box and a ceiling beam (entry faces), and the
// §5.2 rule on single pixels. Tolerance 1e-12 m (double, a few roundings). The realistic style's
// additions: cylinder and ellipsoid props against their closed forms, Lambert's projected solid
// angle of a square and a disc against theirs, windows/doors painted in the wall plane (the GT is
// the wall's), rugs on the floor (floor), curtains as objects, shadow segments through walls and
// openings.
#include <gtest/gtest.h>

#include <cmath>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/conventions.h"
#include "synth/area_light.h"
#include "synth/prop_intersection.h"
#include "synth/realistic_materials.h"
#include "synth/scene_occlusion.h"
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

TEST(SynthRayCast, CylinderAndEllipsoidPropsEqualTheirClosedForms) {
  SynthScene s = box_scene();
  Prop pot;
  pot.shape = PropShape::Cylinder;
  pot.box = {{1.0, 1.1, 1.0}, {1.4, 1.5, 1.4}};  // r 0.2 about (1.2, 1.2), 0.4 m high on the floor
  Prop leaves;
  leaves.shape = PropShape::Ellipsoid;
  leaves.box = {{-1.0, -0.2, 1.5}, {-0.4, 0.6, 2.5}};  // centre (−0.7, 0.2, 2.0), radii 0.3, 0.4, 0.5
  s.props = {pot, leaves};
  double th, ph;
  // cylinder side: the point of the circle facing the camera, at mid height
  const Eigen::Vector2d c(1.2, 1.2);
  const Eigen::Vector2d side = c - 0.2 * c.normalized();
  const Eigen::Vector3d p_side(side.x(), 1.3, side.y());
  angles_to(p_side, &th, &ph);
  SceneHit h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Prop);
  EXPECT_EQ(h.cls, SurfaceClass::Object);
  EXPECT_FALSE(h.background());
  EXPECT_NEAR(h.t, p_side.norm(), 1e-12);
  EXPECT_NEAR(h.normal.dot(Eigen::Vector3d(-c.x(), 0, -c.y()).normalized()), 1.0, 1e-12);
  // cylinder top cap (y = 1.1 seen from above: D·sin φ = 1.1)
  angles_to({1.25, 1.1, 1.15}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Prop);
  EXPECT_NEAR(h.t * std::sin(ph), 1.1, 1e-12);
  EXPECT_EQ(h.normal, Eigen::Vector3d(0, -1, 0));
  // ellipsoid: a ray along the z axis of its centre's direction... take the point of the surface
  // x = −0.7, y = 0.2, z = 1.5 (its near pole on z): the ray to it enters there only if that is
  // the first root; check against the quadratic solved here.
  const Eigen::Vector3d ctr(-0.7, 0.2, 2.0), rad(0.3, 0.4, 0.5);
  for (const Eigen::Vector3d target : {Eigen::Vector3d(-0.7, 0.2, 2.0), Eigen::Vector3d(-0.6, 0.0, 1.9)}) {
    angles_to(target, &th, &ph);
    const Eigen::Vector3d d = geometry::ray_direction(th, ph);
    const Eigen::Vector3d ds = d.cwiseQuotient(rad), os = (-ctr).cwiseQuotient(rad);
    const double a = ds.squaredNorm(), b = os.dot(ds), cc = os.squaredNorm() - 1.0;
    const double want = (-b - std::sqrt(b * b - a * cc)) / a;
    h = cast_scene_ray(s, th, ph);
    EXPECT_EQ(h.source, HitSource::Prop);
    EXPECT_EQ(h.index, 1);
    EXPECT_NEAR(h.t, want, 1e-12);
    const Eigen::Vector3d q = (want * d - ctr).cwiseQuotient(rad);
    EXPECT_NEAR(q.squaredNorm(), 1.0, 1e-12);
  }
}

TEST(SynthRayCast, AreaLightSolidAngleEqualsTheClosedForms) {
  // Disc of radius R at height h straight above a point facing it: Ω⊥ = πR²/(R² + h²). The
  // 12-gon of the disc's area is within 0.5 % of it near, the point-source form within 1 % far.
  AreaLight disc;
  disc.shape = LightShape::Disc;
  disc.centre = Eigen::Vector3d(0, -1, 0);
  disc.half_u = Eigen::Vector3d(0.3, 0, 0);
  disc.half_v = Eigen::Vector3d(0, 0, 0.3);
  disc.normal = Eigen::Vector3d(0, 1, 0);
  for (double hgt : {0.2, 0.5, 1.0, 3.0, 6.0}) {
    const Eigen::Vector3d p(0, -1 + hgt, 0);
    const double want = kPi * 0.09 / (0.09 + hgt * hgt);
    EXPECT_NEAR(projected_solid_angle(disc, p, Eigen::Vector3d(0, -1, 0)), want, 0.01 * want) << hgt;
  }
  // Square of side 2a seen from distance h on its axis: Ω⊥ = 4·(a/√(a²+h²))·atan(a/√(a²+h²)).
  AreaLight sq;
  sq.centre = Eigen::Vector3d(0, 0, 2.0);
  sq.half_u = Eigen::Vector3d(0.5, 0, 0);
  sq.half_v = Eigen::Vector3d(0, 0.5, 0);
  sq.normal = Eigen::Vector3d(0, 0, -1);
  for (double hgt : {0.3, 1.0, 2.0}) {
    const double a = 0.5, k = a / std::sqrt(a * a + hgt * hgt);
    const double want = 4.0 * k * std::atan(k);
    EXPECT_NEAR(projected_solid_angle(sq, Eigen::Vector3d(0, 0, 2.0 - hgt), Eigen::Vector3d(0, 0, 1)), want, 1e-9);
  }
  // Behind the light, or the light behind the surface: nothing. Half behind: clipped, less.
  EXPECT_EQ(projected_solid_angle(sq, Eigen::Vector3d(0, 0, 3.0), Eigen::Vector3d(0, 0, -1)), 0.0);
  EXPECT_EQ(projected_solid_angle(sq, Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, -1)), 0.0);
  const double full = projected_solid_angle(sq, Eigen::Vector3d(0, 0, 1.7), Eigen::Vector3d(0, 0, 1));
  const double half = projected_solid_angle(sq, Eigen::Vector3d(0, 0, 1.7), Eigen::Vector3d(1, 0, 0));
  EXPECT_GT(half, 0.0);
  EXPECT_LT(half, full);
  // light_point covers the light: the rectangle's corners and the disc's rim
  EXPECT_NEAR((light_point(sq, 0.0, 0.0) - Eigen::Vector3d(-0.5, -0.5, 2.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((light_point(disc, 1.0, 0.5) - disc.centre).norm(), 0.3, 1e-12);
  EXPECT_TRUE(light_covers(disc, Eigen::Vector3d(0.2, -1, 0.2)));
  EXPECT_FALSE(light_covers(disc, Eigen::Vector3d(0.25, -1, 0.25)));
}

TEST(SynthRayCast, WindowsDoorsAndRugsKeepTheRoomsGroundTruth) {
  SynthScene s = box_scene();
  s.style = SynthStyle::Realistic;
  // a window on edge 2 (z = 3.1) over x_c ∈ [−0.5, 0.7] (along 2.1..3.3), 0.9..2.1 m above the floor
  Window w;
  w.rect = {2, 2.1, 3.3, 1.5 - 2.1, 1.5 - 0.9};
  s.windows.push_back(w);
  ClosedDoor d;
  d.rect = {1, 1.0, 1.9, 1.5 - 2.05, 1.5};  // edge 1: x = 2.8, z_c −0.9 .. 0.0
  s.doors.push_back(d);
  Rug rug;
  rug.lo = {-0.5, 0.5};
  rug.hi = {0.5, 1.5};
  s.rugs.push_back(rug);
  Prop curtain;
  curtain.kind = PropKind::Curtain;
  curtain.box = {{0.6, -0.7, 3.0}, {0.9, 1.49, 3.07}};
  s.props.push_back(curtain);
  double th, ph;
  // glass: depth is the wall plane, label wall, background, and it glows with the outdoors
  const Eigen::Vector3d glass(0.0, 0.0, 3.1);
  angles_to(glass, &th, &ph);
  SceneHit h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Room);
  EXPECT_EQ(h.cls, SurfaceClass::Wall);
  EXPECT_TRUE(h.background());
  EXPECT_NEAR(h.t, glass.norm(), 1e-12);
  SurfaceLook look = realistic_surface(s, h, geometry::ray_direction(th, ph));
  EXPECT_FALSE(look.lit);
  EXPECT_GT(look.emission.maxCoeff(), 0.0);
  // the closed door: the wall x = 2.8
  const Eigen::Vector3d door(2.8, 0.5, -0.5);
  angles_to(door, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Room);
  EXPECT_EQ(h.cls, SurfaceClass::Wall);
  EXPECT_NEAR(h.t, door.norm(), 1e-12);
  // the rug: floor, D·sin φ = h_c
  angles_to({0.0, 1.5, 1.0}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.cls, SurfaceClass::Floor);
  EXPECT_TRUE(h.background());
  EXPECT_NEAR(h.t * std::sin(ph), 1.5, 1e-12);
  // the curtain in front of the window's edge: an object, not background
  angles_to({0.75, 0.0, 3.0}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Prop);
  EXPECT_EQ(h.cls, SurfaceClass::Object);
  EXPECT_FALSE(h.background());
  EXPECT_NEAR(h.t, Eigen::Vector3d(0.75, 0.0, 3.0).norm(), 1e-12);
}

TEST(SynthRayCast, ShadowSegmentsStopAtWallsButPassOpenings) {
  SynthScene s = box_scene();
  WallOpening o;
  o.edge = 2;
  o.s0 = 2.3;
  o.s1 = 3.3;
  o.y_top = -0.5;
  o.y_bottom = 1.5;
  o.volume = {{-0.5, -0.9, 3.1}, {0.6, 1.5, 5.1}};
  s.openings.push_back(o);
  Furniture f;
  f.box = {{1.0, 0.7, -0.5}, {2.0, 1.5, 0.5}};
  s.furniture.push_back(f);
  EXPECT_FALSE(segment_blocked(s, {0, 0, 0}, {0.0, 0.5, 4.0}));  // through the doorway
  EXPECT_TRUE(segment_blocked(s, {0, 0, 0}, {2.0, 0.5, 4.0}));   // through the wall beside it
  EXPECT_TRUE(segment_blocked(s, {0, 1.2, 0}, {3.0, 1.2, 0}));   // through the furniture
  EXPECT_FALSE(segment_blocked(s, {0, 0, 0}, {0.0, -1.3, 1.0}));  // to the ceiling
  // first_occluder: the floor 1.5 m below, the furniture's face at x = 1
  EXPECT_NEAR(first_occluder(s, {0, 0, 0}, {0, 1, 0}, 1e-6, 10.0), 1.5, 1e-12);
  EXPECT_NEAR(first_occluder(s, {0, 1.0, 0}, {1, 0, 0}, 1e-6, 10.0), 1.0, 1e-12);
  // through the doorway nothing of the room is in the way (the volume itself is not an occluder)
  EXPECT_EQ(first_occluder(s, {0, 0, 0}, {0, 0, 1}, 1e-6, 10.0), 10.0);
  EXPECT_NEAR(first_occluder(s, {0, 0, 0}, {0, 0, 1}, 1e-6, 0.6), 0.6, 1e-12);
}

TEST(SynthRayCast, TablesOnLegsShowTheFloorBelowTheirTop) {
  SynthScene s = box_scene();
  Furniture f;
  f.kind = FurnitureKind::Table;
  f.box = {{1.0, 0.75, -0.5}, {2.0, 1.5, 0.5}};  // 0.75 m high, 1 × 1 m
  f.on_legs = true;
  s.furniture.push_back(f);
  AxisBox parts[5];
  ASSERT_EQ(furniture_parts(f, parts), 5);
  const double leg = parts[1].hi.x() - parts[1].lo.x();
  EXPECT_NEAR(leg, 0.06, 1e-12);
  EXPECT_NEAR(parts[0].hi.y() - parts[0].lo.y(), 0.04, 1e-12);
  double th, ph;
  // under the top, between the legs: the floor (D·sin φ = h_c), background
  angles_to({1.5, 1.5, 0.0}, &th, &ph);
  SceneHit h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.cls, SurfaceClass::Floor);
  EXPECT_EQ(h.source, HitSource::Room);
  EXPECT_NEAR(h.t * std::sin(ph), 1.5, 1e-12);
  // the top's front edge face (x = 1, 2 cm below the top surface) and the top surface
  angles_to({1.0, 0.77, 0.0}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Furniture);
  EXPECT_NEAR(h.t, Eigen::Vector3d(1.0, 0.77, 0.0).norm(), 1e-12);
  angles_to({1.5, 0.75, 0.2}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Furniture);
  EXPECT_EQ(h.normal, Eigen::Vector3d(0, -1, 0));
  // a leg's face at x = 1 (the leg at the corner x 1..1.06, z −0.5..−0.44)
  angles_to({1.0, 1.2, -0.47}, &th, &ph);
  h = cast_scene_ray(s, th, ph);
  EXPECT_EQ(h.source, HitSource::Furniture);
  EXPECT_NEAR(h.t, Eigen::Vector3d(1.0, 1.2, -0.47).norm(), 1e-12);
  // shadows: a point on the floor under the table sees past the legs sideways, not up
  EXPECT_TRUE(segment_blocked(s, {1.5, 1.4999, 0.0}, {1.5, -1.3, 0.0}));
  EXPECT_FALSE(segment_blocked(s, {1.5, 1.4999, 0.0}, {-1.0, 1.4, 0.0}));
}
