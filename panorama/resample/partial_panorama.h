#pragma once
// A partial panorama (`pagc infer --vfov DEG`): an image that covers 360° horizontally and DEG
// vertically, centred on the horizon, placed on the full 2:1 equirectangular canvas the network
// expects (docs/spec/GEOMETRY.md §1.1).
//
// Canvas: width W (the image's), height C = W/2. Its rows whose centre latitude lies inside the
// band, |φ(y)| < DEG/2, hold the image; there are B of them, B ≈ C·DEG/180, symmetric about the
// horizon (rows top .. top+B−1). When the image has B rows (square pixels, the usual case) they
// are copied as they are; otherwise (the stated DEG and the image's aspect differ by a few rows)
// the image is resampled vertically to B rows (bicubic). Rows outside the band are padded by
// replicating the band's first/last row: the network then sees a plain continuation of the
// ceiling and floor instead of the strong artificial black edge that zero padding would give,
// which its layout decoder would take for a room boundary.
//
// Padded pixels carry no information: every output marks them invalid (band_row_valid).
#include <cstdint>
#include <vector>

#include "panorama/image_input.h"
#include "panorama/resample/sample_grid.h"

namespace pagc::resample {

struct PanoramaBand {
  double vfov_deg = 0;               // DEG
  int image_width = 0, image_height = 0;
  int canvas_width = 0, canvas_height = 0;  // W, W/2
  int top = 0, rows = 0;             // canvas rows top .. top+rows−1 hold the image
  bool rows_resampled() const { return rows != image_height; }
  double half_vfov_rad() const;  // DEG/2 in radians: the rows kept are those with |φ| < DEG/2
  // What the band covers as placed: rows·180/C degrees, from φ = −that/2 to +that/2 (a whole
  // number of canvas rows; within a row of DEG). The outputs use this, so they agree with the
  // placement exactly.
  double band_vfov_deg() const;
};

// Checks and plans. Throws Error(InvalidArgument) with one line naming the problem when DEG is not
// in (0, 180), the width is odd or below 8, the image is taller than a 2:1 panorama (its aspect
// means more than 180° at square pixels), or the image's rows and DEG disagree by more than 5 %
// (and one row): the aspect implies 360·H/W degrees.
PanoramaBand plan_panorama_band(int image_width, int image_height, double vfov_deg);

// The 2:1 canvas, band placed and the rest padded (see above).
RgbImage place_on_canvas(const RgbImage& image, const PanoramaBand& band);

// Per row of a 2:1 grid of `grid_height` rows covering the whole sphere (the model's canvas, or the
// canvas at the output size): 1 when the row's centre latitude lies inside the band as placed,
// |φ| < band_vfov/2 (on the canvas itself: exactly rows top .. top+rows−1).
std::vector<uint8_t> band_row_valid(const PanoramaBand& band, int grid_height);

// Where the image's own pixels (image_width × image_height, the band) fall on a 2:1 source grid of
// src_width × src_height covering the whole sphere: same longitude per column, and row Y where
// the placement put it, canvas row top + (Y + ½)·rows/H − ½ (latitude band_vfov·((Y + ½)/H − ½)).
SampleGrid band_grid(const PanoramaBand& band, int src_width, int src_height);

// Values on the image's band grid (image_height × image_width) spread over the canvas
// (canvas_height × image_width): band row r takes the band value at its latitude (nearest image
// row under the placement; the very rows when rows == image_height), rows outside get `fill`.
std::vector<float> band_to_canvas(const std::vector<float>& band_values, const PanoramaBand& band, float fill);

}  // namespace pagc::resample
