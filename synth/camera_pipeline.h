#pragma once
// The simulated camera (docs/SYNTH.md, "Camera model"), applied to the scene's linear light:
//   1. auto-exposure   gain = target·2^bias / metered, metered = the cos φ-weighted geometric
//                      mean luminance (Rec. 709 weights), gain clamped to [1/16, 16]
//   2. white balance   per-channel gains (CameraModel::wb_gain), folded into step 3's gains
//   3. stitching       per-lens vignetting, exposure and colour, seams, misalignment
//                      (lens_stitching.h)
//   4. blur            Gaussian on the sphere (panorama_blur.h)
//   5. sensor noise    shot + read, luminance and chroma (sensor_noise.h)
//   6. tone curve      shoulder, sRGB, S-curve; ≥ white point clips to 255 (tone_curve.h)
//   7. tripod patch    the nadir rows covered (tripod_patch.h), on display values
//   8. 8-bit           round(255·y)
//   9. JPEG            encoded at the drawn quality and decoded (OpenCV's libjpeg, 4:2:0)
// Ground truth is not an input: nothing here can change depth, masks or layout.
#include "panorama/image_input.h"
#include "synth/camera_model.h"
#include "synth/float_rgb_image.h"
#include "synth/panorama_renderer.h"

namespace pagc::synth {

// The camera's linear input: the renderer's unclipped linear image (RenderedPanorama::linear,
// highlights above 1 included, so windows and lamps can blow out), or, for a panorama without
// one, the inverse of the 8-bit rgb's encoding, (v/255)^2.2 (dither and clamp not undone).
FloatRgbImage camera_input_linear(const RenderedPanorama& image);

// The luminance that auto-exposure meters (step 1).
double metered_luminance(const FloatRgbImage& linear);

// JPEG encode at `quality` (1..100) and decode back (step 9). Throws pagc::Error(Internal) if
// OpenCV fails.
RgbImage jpeg_roundtrip(RgbImage rgb, int quality);

struct CameraOutput {
  RgbImage rgb;
  CameraApplied applied;
};

// Takes the linear image by value and works in it (pass an rvalue: a fresh W×H×3 float image
// costs first-touch page faults comparable to a stage).
CameraOutput apply_camera(FloatRgbImage linear, const CameraModel& model);

}  // namespace pagc::synth
