#pragma once
// A model-size Result on another pixel grid (`pagc infer --output-size original`, `--vfov`).
//
// The network runs at its input size (e.g. 256×128); these map its per-pixel outputs onto the
// photo's own pixels:
//   D_p, D_b    edge-aware (panorama/resample/edge_aware_upsample.h): joint bilateral upsampling
//               guided by the photo with a depth-similarity term, so walls stay sharp
//   w, σ(z_bg), σ(z_ir)   bilinear (smooth maps)
//   valid(D_b)  bilinear, then ≥ ½ → 1 (it stays a 0/1 flag)
//   D_f         recomposed at the new size, w·D_b + (1 − w)·D_p from the upsampled maps, so the
//               fusion identity (docs/spec/GEOMETRY.md §5.1) holds exactly at every output pixel; upsampling
//               D_f itself would break it wherever w changes
// Layout: the per-column φ_c, φ_f and corner logits are resampled periodically to the new width
// (docs/spec/GEOMETRY.md §3.3, different resolutions), the decoded corners and peaks are rescaled to the
// output grid (continuous index coordinates, pixel centres onto pixel centres).
// Scalars (h_c, h_u, κ, timings, ...) are unchanged. Unlike Model::run, this is host-only work.
#include "api/pagc.h"
#include "panorama/resample/edge_aware_upsample.h"
#include "panorama/resample/partial_panorama.h"

namespace pagc {

// `photo`: the panorama the model-size result `r` was computed from, at any size (2:1, or not 2:1
// when it was stretched to the model's input: the stretch is undone); the result, its layout too,
// comes back at photo.width × photo.height. Throws Error(InvalidArgument) when r's maps do not
// match its size or the photo is not 8-bit RGB.
Result upsample_result(const Result& r, const RgbImage& photo, const resample::EdgeAwareOptions& options = {});

// A partial panorama: `r` was computed from place_on_canvas(band_image, band) (resized to the
// model); the result comes back on the band image's own pixels (band.image_width ×
// band.image_height, no padding). Its layout refers to the 2:1 canvas of that width
// (band.canvas_width × band.canvas_height).
Result upsample_result_to_band(const Result& r, const RgbImage& band_image, const resample::PanoramaBand& band,
                               const resample::EdgeAwareOptions& options = {});

// A model-size result of a partial panorama: the rows of r's 2:1 grid outside the band
// (band_row_valid) become invalid: D_p, D_f, D_b NaN (written as 0 by the depth PNG, skipped by
// the point cloud and meshes), valid, w and the probabilities 0.
void invalidate_outside_band(Result& r, const resample::PanoramaBand& band);

// The layout of `l` (decoded on a width_from × height_from grid) on a width_to × height_to grid.
LayoutResult rescale_layout(const LayoutResult& l, int width_from, int height_from, int width_to, int height_to);

}  // namespace pagc
