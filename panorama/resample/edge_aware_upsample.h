#pragma once
// Edge-aware upsampling of a model-size depth map to a larger grid: joint bilateral upsampling
// (Kopf, Cohen, Lischinski, Uyttendaele, "Joint Bilateral Upsampling", SIGGRAPH 2007) guided by
// the full-resolution photo, with a depth-similarity term so that no output value is an average
// of the two sides of a depth jump (a wall edge, furniture in front of a wall).
//
// For output pixel p at continuous source position s(p) = (src_x, src_y) (sample_grid.h), over
// the 2×2 source pixels q around it (columns wrapped at the seam, rows clamped):
//   b(q)   = the bilinear weight of q at s(p)                 spatial (a tent of one source pixel)
//   c(q)   = exp(−|I(p) − I↓(q)|² / 2σ_c²)                   guide colour: I the output-size
//                                                            photo, I↓ the photo at the source size
//   r      = argmax_q b·c   the source pixel most like p: which side of an edge p is on
//   d(q)   = exp(−(ln D(q) − ln D(r))² / 2σ_d²)              depth similarity to r, relative
//   D(p)   = Σ b d D(q) / Σ b d
// This is joint bilateral upsampling with the bilinear tent as its spatial kernel and the range
// term split in two: the colour only chooses the side, the depth term keeps the other side out.
// On a smooth surface (the 4 depths within a few %) it is plain bilinear interpolation, texture
// or not; at a jump of 2× the other side weighs e^−6 (0.25 %) of its bilinear weight, so no
// value between the two depths appears (jumps below ~1.3× are blended, as steep smooth ramps —
// the floor near the horizon, walls seen at grazing angles — must be). Measured on rendered
// rooms (tests/test_edge_aware_upsample.cpp): at depth jumps, mean absolute error 37 % below
// bilinear, RMSE about the same (a wrong side costs the whole jump), elsewhere equal to bilinear.
// Source depths that are not finite and > 0 take no part; a pixel none of whose 4 (of non-zero
// bilinear weight) is valid gets their plain bilinear value (NaN if one is NaN).
// Cost: 4 taps per output pixel, rows split over cv::parallel_for_.
#include <vector>

#include "panorama/image_input.h"
#include "panorama/resample/sample_grid.h"

namespace pagc::resample {

struct EdgeAwareOptions {
  double sigma_colour = 6.0;  // 8-bit RGB, Euclidean (tuned on the rendered rooms: 6 beat 8 and 12)
  double sigma_depth = 0.2;   // on ln D (≈ relative depth difference; 0.1 hurt steep smooth ramps)
};

// depth: grid.src_height × grid.src_width row-major, metres. guide: grid.width × grid.height RGB
// (the photo at the output size); guide_at_source: grid.src_width × grid.src_height (the photo at
// the model's size, e.g. resize_area_rgb of it). Returns grid.height × grid.width. Throws
// Error(InvalidArgument) on a size mismatch or a non-positive σ.
std::vector<float> upsample_depth_edge_aware(const std::vector<float>& depth, const SampleGrid& grid,
                                             const RgbImage& guide, const RgbImage& guide_at_source,
                                             const EdgeAwareOptions& options = {});

// Area-averaged downsampling (OpenCV INTER_AREA): the colour of each source pixel's footprint,
// the right I↓ for the colour term (bicubic would alias fine texture).
RgbImage resize_area_rgb(const RgbImage& image, int width, int height);

}  // namespace pagc::resample
