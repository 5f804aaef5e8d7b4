#pragma once
// Visibility queries from any point of a synthetic room, for the realistic style's shadow and
// ambient-occlusion rays (the camera rays stay in scene_ray_cast.h).
//
// The occluders are the walls of the plan (vertical rectangles with the openings cut out), the
// floor and ceiling planes, structures, furniture and props. Points are taken inside the room
// (between floor and ceiling, inside the plan or in an opening's volume); a segment from such a
// point to another leaves through a wall only where an opening is, so opening volumes need no
// test of their own.
#include <Eigen/Core>

#include "synth/synth_scene.h"

namespace pagc::synth {

// Distance to the first occluder along o + t·d (d unit) with t in (t_min, t_max); t_max if none.
double first_occluder(const SynthScene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      double t_max);

// Whether anything lies strictly between p and q (shadow ray; the end points' own surfaces are
// excluded by a small margin at both ends).
bool segment_blocked(const SynthScene& scene, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

}  // namespace pagc::synth
