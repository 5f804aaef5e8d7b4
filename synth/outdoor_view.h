#pragma once
// What a window's glass shows (realistic style): the outdoors as a function of the ray direction
// only (it is far away, so it does not move with the point on the glass): a sky from a bright
// horizon to a deeper zenith, a skyline of block buildings and rounded tree crowns seeded per
// window, and the ground below the horizon. Linear RGB relative to the room's sky radiance
// (RealisticLook::sky_radiance), so windows are the brightest things in the panorama (> 1).
#include <Eigen/Core>

#include "synth/synth_scene.h"

namespace pagc::synth {

Eigen::Vector3d outdoor_radiance(const SynthScene& scene, const Window& window, const Eigen::Vector3d& dir);

}  // namespace pagc::synth
