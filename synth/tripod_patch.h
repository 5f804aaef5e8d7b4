#pragma once
// What a real 360 capture has at the nadir, where the tripod stood: ZInD, Matterport and
// consumer-camera panoramas hide it under a blurred smear, a plain black or grey disc or a logo.
// A disc of angular radius r around φ = +90° is, in the equirectangular image, the bottom rows
// y ≥ H − round(fraction·H) (at least one row): the patch replaces exactly those rows.
//   smear  each patch row is the row just above the patch, box-blurred with a width growing to a
//          quarter turn toward the nadir and faded to that row's mean colour (the stretched
//          look of nadir inpainting)
//   disc   tripod_colour; the 1% of rows above it blend into it (a soft edge)
//   logo   a disc in tripod_colour with a ring, a centre dot and a band of glyph-like blocks
//          around it in tripod_accent, drawn in the disc's own polar coordinates (so it is the
//          same at every resolution)
// The ground truth is not touched: the floor under the patch stays floor.
#include "synth/camera_model.h"
#include "synth/float_rgb_image.h"

namespace pagc::synth {

// First covered row at height h, or −1 for TripodPatchKind::None.
int tripod_first_row(const CameraModel& m, int height);

// On display values in [0, 1]. Returns tripod_first_row.
int apply_tripod_patch(FloatRgbImage& img, const CameraModel& m);

}  // namespace pagc::synth
