#include "api/result_resample.h"

#include <cmath>
#include <limits>
#include <string>

#include "panorama/geometry/conventions.h"
#include "panorama/resample/bilinear_upsample.h"

namespace pagc {
namespace {

std::vector<float> periodic_columns(const std::vector<float>& v, int width) {
  if (v.empty()) return {};
  const std::vector<double> d(v.begin(), v.end());
  const std::vector<double> r = geometry::resample_columns_periodic(d, width);
  return std::vector<float>(r.begin(), r.end());
}

void check_model_result(const Result& r) {
  const size_t n = size_t(r.width) * r.height;
  if (r.width <= 0 || r.height <= 0 || r.predicted_depth.size() != n || r.fused_depth.size() != n)
    throw Error(ErrorKind::InvalidArgument, "upsample_result: the result's maps do not match its " +
                                                std::to_string(r.width) + "x" + std::to_string(r.height) + " grid");
}

// Every per-pixel map of r through `grid`; layout onto the 2:1 grid of grid.width.
Result resample_maps(const Result& r, const resample::SampleGrid& grid, const RgbImage& guide,
                const RgbImage& guide_at_model, int layout_width, int layout_height,
                const resample::EdgeAwareOptions& options) {
  Result o = r;  // scalars, timings, dispatches
  o.width = grid.width;
  o.height = grid.height;
  const auto depth = [&](const std::vector<float>& v) {
    return v.empty() ? v : resample::upsample_depth_edge_aware(v, grid, guide, guide_at_model, options);
  };
  const auto smooth = [&](const std::vector<float>& v) {
    return v.empty() ? v : resample::upsample_bilinear(v, grid);
  };
  o.predicted_depth = depth(r.predicted_depth);
  o.background_depth = depth(r.background_depth);
  o.fusion_weight = smooth(r.fusion_weight);
  o.background_prob = smooth(r.background_prob);
  o.irregular_prob = smooth(r.irregular_prob);
  o.background_valid = smooth(r.background_valid);
  for (float& v : o.background_valid) v = v >= 0.5f ? 1.0f : 0.0f;
  if (o.background_depth.empty()) {
    o.fused_depth = o.predicted_depth;  // no layout decoder: D_f = D_p
  } else {
    o.fused_depth.resize(o.predicted_depth.size());
    for (size_t i = 0; i < o.fused_depth.size(); ++i) {
      const float w = o.fusion_weight[i];
      // w = 0 keeps D_p as it is (even where D_b is NaN).
      o.fused_depth[i] = w > 0.0f ? w * o.background_depth[i] + (1.0f - w) * o.predicted_depth[i] : o.predicted_depth[i];
    }
  }
  if (r.layout) o.layout = rescale_layout(*r.layout, r.width, r.height, layout_width, layout_height);
  return o;
}

}  // namespace

LayoutResult rescale_layout(const LayoutResult& l, int wf, int hf, int wt, int ht) {
  LayoutResult o = l;
  o.corner_logit = periodic_columns(l.corner_logit, wt);
  o.phi_ceil = periodic_columns(l.phi_ceil, wt);
  o.phi_floor = periodic_columns(l.phi_floor, wt);
  // Pixel centre onto pixel centre: c' = (c + ½)·s − ½.
  const double sx = double(wt) / wf, sy = double(ht) / hf;
  auto& corners = o.decoded.corners;
  corners.width = wt;
  corners.height = ht;
  for (auto& k : corners.corners) {
    k.x = (k.x + 0.5) * sx - 0.5;
    k.y_ceil = (k.y_ceil + 0.5) * sy - 0.5;
    k.y_floor = (k.y_floor + 0.5) * sy - 0.5;
  }
  for (int& p : o.decoded.peaks) p = static_cast<int>(std::lround((p + 0.5) * sx - 0.5));
  return o;
}

Result upsample_result(const Result& r, const RgbImage& photo, const resample::EdgeAwareOptions& options) {
  check_model_result(r);
  if (photo.width <= 0 || photo.height <= 0 || photo.rgb.size() != size_t(photo.width) * photo.height * 3)
    throw Error(ErrorKind::InvalidArgument, "upsample_result: the photo " + std::to_string(photo.width) + "x" +
                                                std::to_string(photo.height) + " is not an 8-bit RGB image");
  const resample::SampleGrid grid = resample::scaled_grid(r.width, r.height, photo.width, photo.height);
  return resample_maps(r, grid, photo, resample::resize_area_rgb(photo, r.width, r.height), photo.width, photo.height,
                  options);
}

Result upsample_result_to_band(const Result& r, const RgbImage& band_image, const resample::PanoramaBand& band,
                               const resample::EdgeAwareOptions& options) {
  check_model_result(r);
  const RgbImage canvas = resample::place_on_canvas(band_image, band);  // checks the image's size
  const resample::SampleGrid grid = resample::band_grid(band, r.width, r.height);
  return resample_maps(r, grid, band_image, resample::resize_area_rgb(canvas, r.width, r.height), band.canvas_width,
                  band.canvas_height, options);
}

void invalidate_outside_band(Result& r, const resample::PanoramaBand& band) {
  const std::vector<uint8_t> rows = resample::band_row_valid(band, r.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto clear = [&](std::vector<float>& v, float value) {
    if (v.size() != size_t(r.width) * r.height) return;  // absent (that decoder is missing)
    for (int y = 0; y < r.height; ++y)
      if (!rows[y]) std::fill_n(v.begin() + size_t(y) * r.width, r.width, value);
  };
  clear(r.predicted_depth, nan);
  clear(r.fused_depth, nan);
  clear(r.background_depth, nan);
  clear(r.background_valid, 0.0f);
  clear(r.fusion_weight, 0.0f);
  clear(r.background_prob, 0.0f);
  clear(r.irregular_prob, 0.0f);
}

}  // namespace pagc
