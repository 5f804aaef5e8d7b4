#pragma once
// A 360 camera's panorama is stitched from N lenses (2: dual fisheye ... 6). Lens k sees the
// sector of longitudes [s0 + k·360/N, s0 + (k+1)·360/N) (s0 = first_seam_deg), its axis on the
// horizon at the sector's centre. Each lens darkens away from its axis (vignetting
// 1 − v_k·(1 − cos α), α the angle between the ray and the axis: 1 on the axis, 1 − v_k at 90°,
// which is a dual fisheye's seam and, for every N, the poles) and has its own exposure and colour
// response, so the sectors meet in vertical seams. Across each seam the two lenses' images are
// cross-faded linearly over ±seam_blend_deg; a misaligned lens samples the scene moved by
// (shift_x, shift_y) pixels, which shows as a break at its seams.
#include <array>

#include "synth/camera_model.h"
#include "synth/float_rgb_image.h"

namespace pagc::synth {

// Sector of longitude θ (radians, docs/spec/GEOMETRY.md §1.1) in 0..N−1.
int lens_of_longitude(const CameraModel& m, double theta);
// Longitude (radians) of lens k's axis.
double lens_axis_longitude(const CameraModel& m, int k);
// 1 − v·(1 − cos φ·cos(θ − axis)).
double lens_vignetting_gain(const CameraModel& m, int k, double theta, double phi);

// Each pixel's output = Σ over the one or two lenses that see it of
// blend weight · channel_gain[c] · lens exposure · lens colour[c] · vignetting · input(shifted).
// channel_gain carries the rig-wide exposure and white balance. In place; records the shift and
// blend in pixels in *applied.
void stitch_lenses(FloatRgbImage& img, const CameraModel& m, const std::array<double, 3>& channel_gain,
                   CameraApplied* applied);

}  // namespace pagc::synth
