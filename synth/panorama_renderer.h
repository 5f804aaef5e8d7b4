#pragma once
// Renders a synthetic scene as an equirectangular panorama (docs/spec/GEOMETRY.md §1.1 pixel grid).
//
// Depth, labels and masks come from one ray through each pixel centre, θ(x) = 2π(x+½)/W − π,
// φ(y) = π(y+½)/H − π/2, so they are exact at the pixel the GT refers to. The colour averages
// rgb_samples² rays on a stratified grid inside the pixel (offsets (i+½)/n − ½) in linear RGB,
// then applies the sRGB-like gamma 1/2.2 and a ±1.5-level dither hashed from (seed, x, y).
// The scene's style picks the shading: plain (surface_shading.h) or realistic (realistic_shading.h:
// area lights, soft shadows, occlusion). The linear average is kept too (`linear`), unclipped, for
// a camera model applied later.
#include <cstdint>
#include <vector>

#include "panorama/image_input.h"
#include "synth/scene_ray_cast.h"
#include "synth/synth_scene.h"

namespace pagc::synth {

struct RenderOptions {
  int width = 1024, height = 512;
  int rgb_samples = 2;  // per axis, 1..8
};

struct RenderedPanorama {
  int width = 0, height = 0;
  RgbImage rgb;                       // 8-bit: gamma 1/2.2 of the clipped linear colour, dithered
  std::vector<float> linear;          // H×W×3 linear RGB before the gamma, about [0, 1], highlights above
  std::vector<double> depth;          // H×W, Euclidean range at the pixel centre, metres
  std::vector<SurfaceClass> label;    // H×W
  std::vector<HitSource> source;      // H×W
  std::vector<uint8_t> background;    // H×W, 1: wall/floor/ceiling (room, openings, structures)
};

// Throws pagc::Error(InvalidArgument) on a size that is not W = 2H ≥ 8 or bad rgb_samples.
RenderedPanorama render_panorama(const SynthScene& scene, const RenderOptions& options);

}  // namespace pagc::synth
