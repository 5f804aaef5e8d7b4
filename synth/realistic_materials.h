#pragma once
// The realistic style's surfaces (deterministic, from world coordinates like the plain ones):
//   walls    paint with low-frequency blotches and dirt towards the floor, wallpaper (damask-like
//            lattice of a second tone), brick (running bond, mortar), concrete (mottled, form-tie
//            holes); the baseboard; windows (frame, glazing bars, blinds, glass showing the
//            outdoors), closed doors (frame, panelled leaf, handle) and wall art (frame, an
//            abstract picture) drawn in the wall's plane
//   floor    the plain floor (wood, tile, carpet) with rugs painted on it and a gloss
//   ceiling  near-white; ceiling lamps glow
//   objects  furniture as in the plain style; props with wood grain or fabric noise, a TV screen
#include <Eigen/Core>

#include "synth/scene_ray_cast.h"
#include "synth/synth_scene.h"

namespace pagc::synth {

struct SurfaceLook {
  Eigen::Vector3d albedo{0, 0, 0};
  Eigen::Vector3d emission{0, 0, 0};  // radiance leaving the surface by itself (lamps, glass)
  double gloss = 0.0;                 // 0 matte .. 1 polished: strength of the lights' highlight
  bool lit = true;                    // false: emission only (glass, a lamp's face)
};

SurfaceLook realistic_surface(const SynthScene& scene, const SceneHit& hit, const Eigen::Vector3d& dir);

}  // namespace pagc::synth
