#pragma once
// Lighting of the realistic style (pagc-synth/2, docs/SYNTH.md), in linear RGB:
//   L = emission + albedo/π · (E_direct + E_indirect·AO) + highlights
//   E_direct    Σ over area lights of radiance · Ω⊥ (exact, area_light.h) · the fraction of
//               stratified points on the light that a shadow ray reaches (soft shadows)
//               + on a clear day, sunlight through the windows' glass (one hard shadow ray)
//   E_indirect  a constant irradiance standing for the light bounced off the room: look.ambient ×
//               the scene's mean direct irradiance, darkened by ambient occlusion (cosine-weighted
//               rays of 0.6 m; an occluder at distance t counts 1 − t/0.6), so corners, the floor
//               under furniture and wall–floor junctions darken; plus the floor's bounce,
//               floor albedo/2 × the mean direct irradiance × (1 + n_down)/2, so ceilings (lit by
//               nothing else when the lamps are flush in them) and walls take the floor's light
//               and colour
//   highlights  surfaces with gloss ≥ 0.3 mirror the lights: the reflected ray, blurred by a
//               roughness 0.015 + 0.1·(1 − gloss), that meets a light's face unblocked adds its
//               radiance (a window's: the outdoors in that direction) × gloss × Schlick's Fresnel
//               factor; less glossy ones get a Blinn–Phong lobe towards each light's centre, as
//               visible as the light is, at most gloss/4 of its radiance
// Lights giving under 2 % of a point's unshadowed direct light get no shadow rays (taken as
// visible). Shadow and AO rays of one pixel are stratified over all its colour samples (4 shadow rays per
// lamp (2 × 2 strata), 8 per window (8 strata across its width: curtains, jambs and room corners
// hide windows along vertical edges) and 8 AO rays per pixel at 1×1 and 2×2, one per colour sample beyond), with jitter and a
// rotation hashed from the pixel, so the noise is fixed by the seed.
// The exposure maps the mean radiance seen from the camera over a fixed set of 96 directions
// (unshadowed) to 0.32 × look.exposure_bias: it depends on the scene only, not on the image size.
#include <Eigen/Core>
#include <cstdint>

#include "synth/scene_ray_cast.h"
#include "synth/synth_scene.h"

namespace pagc::synth {

struct RealisticExposure {
  double exposure = 1.0;
  Eigen::Vector3d indirect{0, 0, 0};    // E_indirect before occlusion, from every side
  Eigen::Vector3d from_floor{0, 0, 0};  // light bounced off the floor, on surfaces facing down
};

RealisticExposure realistic_exposure(const SynthScene& scene);

// Ω⊥ of every light from the first flat surface a pixel's samples hit: the pixel's other samples
// on the same surface reuse them (a sub-pixel step changes them by far less than the noise).
struct PixelSolidAngles {
  static constexpr int kMaxLights = 16;
  bool valid = false;
  HitSource source = HitSource::Room;
  int index = -1;
  Eigen::Vector3d normal{0, 0, 0};
  double omega[kMaxLights] = {};
};

// Which of a pixel's `count` colour samples this is, and a key of the pixel (for the hashes).
struct PixelSample {
  uint64_t pixel_key = 0;
  int index = 0, count = 1;
  PixelSolidAngles* cache = nullptr;  // optional, reset per pixel
};

Eigen::Vector3d shade_realistic(const SynthScene& scene, const RealisticExposure& exposure, const SceneHit& hit,
                                const Eigen::Vector3d& dir, const PixelSample& sample);

}  // namespace pagc::synth
