#pragma once
// Nearest surface along a camera ray in a synthetic scene, by exact analytic intersection.
//
// The enclosed room uses the min-form of docs/spec/GEOMETRY.md §3.4 with ρ(θ) from
// geometry::first_wall_hit, i.e. the very formula of geometry::render_room_depth:
//   D_wall = ρ(θ)/cos φ,  D_flr = h_c/sin φ (sin φ > 0),  D_ceil = h_u/(−sin φ) (sin φ < 0),
// nearest wins, ties go to the wall. A wall hit that falls inside an opening of that wall
// (s0 ≤ s ≤ s1 along the edge, y_top ≤ y ≤ y_bottom) continues into the opening's volume and
// ends where the ray leaves that box. Structures and furniture are boxes inside the room (slab
// test, entry t > 0); so are the props (synth/prop_intersection.h); the nearest one in front of
// the room surface wins.
#include <Eigen/Core>
#include <cstdint>

#include "synth/synth_scene.h"

namespace pagc::synth {

// Prop: the realistic style's objects (synth_scene.h), boxes, cylinders and ellipsoids.
enum class HitSource : uint8_t { Room = 0, Opening = 1, Structure = 2, Furniture = 3, Prop = 4 };

struct SceneHit {
  double t = 0.0;                  // range along the unit ray, metres (docs/spec/GEOMETRY.md §1.4)
  HitSource source = HitSource::Room;
  int index = -1;                  // room: wall edge (−1 floor/ceiling); else the element's index
  SurfaceClass cls = SurfaceClass::Wall;
  Eigen::Vector3d normal{0, 0, 0};  // unit, on the camera's side of the surface
  // Wall, floor and ceiling of the room, of an opening's volume and of structures; not furniture.
  bool background() const { return source != HitSource::Furniture && source != HitSource::Prop; }
};

// Ray d(θ, φ) from the camera (docs/spec/GEOMETRY.md §1.2). Pass θ(x), φ(y) of a pixel centre for the
// depth of that pixel.
SceneHit cast_scene_ray(const SynthScene& scene, double theta, double phi);

}  // namespace pagc::synth
