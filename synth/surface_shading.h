#pragma once
// Procedural materials and simple lighting of the synthetic scenes (deterministic).
//
// Albedo by surface, from world coordinates (X, Z floor plan, height above the floor) so a scene
// looks the same at every resolution:
//   floor    wood planks (staggered joints, per-plank tone, grain), tiles with grout, or carpet noise
//   walls    paint with low-frequency noise, optional wallpaper stripes, optional baseboard band;
//            an opening's volume uses its own paint
//   ceiling  near-white with faint noise (beams too)
//   objects  their colour with wood grain or fabric noise
// Radiance = albedo · exposure · (ambient + diffuse·max(0, n·l) + fill·max(0, −n·l)), l the
// directional light; surfaces inside an opening's volume get 0.8 of it (less light reaches them).
// The result is linear RGB, about [0, 1].
#include <Eigen/Core>

#include "synth/scene_ray_cast.h"
#include "synth/synth_scene.h"

namespace pagc::synth {

// The plain style's albedo of the surface a camera ray hit (furniture only among the objects:
// props have their own in realistic_materials.h), and of the floor at world (X, Z).
Eigen::Vector3d surface_albedo(const SynthScene& scene, const SceneHit& hit, const Eigen::Vector3d& dir);
Eigen::Vector3d floor_albedo(const Materials& m, double x, double z, uint64_t seed);

Eigen::Vector3d shade_hit(const SynthScene& scene, const SceneHit& hit, const Eigen::Vector3d& dir);

}  // namespace pagc::synth
