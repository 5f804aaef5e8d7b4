#pragma once
// Bilinear resampling of a per-pixel map through a SampleGrid (sample_grid.h): periodic in x (the
// seam), clamped in y. For the smooth maps of an inference (probabilities, the fusion weight);
// depth goes through edge_aware_upsample.h instead, which does not average across walls.
#include <vector>

#include "panorama/resample/sample_grid.h"

namespace pagc::resample {

// src: src_height × src_width row-major. Returns height × width. A non-finite source value
// spreads to every output pixel whose 2×2 neighbourhood holds it. Throws Error(InvalidArgument) on a size mismatch.
std::vector<float> upsample_bilinear(const std::vector<float>& src, const SampleGrid& grid);

}  // namespace pagc::resample
