#include "panorama/output/depth_preview.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "panorama/geometry/height_ratio.h"
#include "panorama/output/grid_check.h"
#include "panorama/output/png_file.h"

namespace pagc::output {

namespace {

int cv_colormap(DepthColormap c) {
  switch (c) {
    case DepthColormap::Turbo: return cv::COLORMAP_TURBO;
    case DepthColormap::Inferno: return cv::COLORMAP_INFERNO;
    case DepthColormap::Viridis: return cv::COLORMAP_VIRIDIS;
  }
  throw Error(ErrorKind::InvalidArgument, "depth preview: unknown colormap");
}

bool valid_depth(float d) { return std::isfinite(d) && d > 0.0f; }

void check_options(const std::string& path, const DepthPreviewOptions& o) {
  const std::string label = path.empty() ? "depth preview" : "depth preview '" + path + "'";
  if (!(o.max_depth_m >= 0.0) || !std::isfinite(o.max_depth_m))
    throw Error(ErrorKind::InvalidArgument, label + ": max_depth_m must be finite and >= 0");
  if (!(0.0 <= o.low_percentile && o.low_percentile < o.high_percentile && o.high_percentile <= 100.0))
    throw Error(ErrorKind::InvalidArgument,
                label + ": percentiles must satisfy 0 <= low < high <= 100");
}

// geometry::percentile_linear's value (linear between the two order statistics around the
// position, in double) by selection instead of a sort; reorders v.
double percentile_in_place(std::vector<float>& v, double p) {
  const double pos = (static_cast<double>(v.size()) - 1.0) * p / 100.0;
  const size_t i = static_cast<size_t>(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  const double lo = v[i];
  if (i + 1 >= v.size()) return lo;
  const double hi = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(i) + 1, v.end());
  const double a = pos - static_cast<double>(i);
  return lo + a * (hi - lo);
}

cv::Mat colourise_bgr(const std::vector<float>& depth_m, int width, int height, const DepthPreviewOptions& o,
                   DepthPreviewRange* used, const std::string& path) {
  require_grid("depth preview", path, depth_m.size(), width, height);
  check_options(path, o);
  const DepthPreviewRange range = depth_preview_range(depth_m, width, height, o);
  if (used) *used = range;
  cv::Mat levels(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int l = depth_preview_level(depth_m[static_cast<size_t>(y) * width + x], range);
      levels.at<uint8_t>(y, x) = static_cast<uint8_t>(l < 0 ? 0 : l);
    }
  cv::Mat bgr;
  cv::applyColorMap(levels, bgr, cv_colormap(o.colormap));
  const cv::Vec3b invalid(o.invalid_rgb[2], o.invalid_rgb[1], o.invalid_rgb[0]);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (!valid_depth(depth_m[static_cast<size_t>(y) * width + x])) bgr.at<cv::Vec3b>(y, x) = invalid;
  return bgr;
}

}  // namespace

int depth_preview_level(float depth_m, const DepthPreviewRange& r) {
  if (!valid_depth(depth_m)) return -1;
  const double span = r.hi_m - r.lo_m;
  if (!(span >= 1e-3)) return 128;
  double t = (static_cast<double>(depth_m) - r.lo_m) / span;
  t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
  return static_cast<int>(std::floor(255.0 * t + 0.5));
}

DepthPreviewRange depth_preview_range(const std::vector<float>& depth_m, int width, int height,
                                      const DepthPreviewOptions& o) {
  require_grid("depth preview", "", depth_m.size(), width, height);
  check_options("", o);
  DepthPreviewRange r;
  // One float copy of the valid depths, selected in place: a photo-size preview needs 4 bytes
  // per pixel here, not a sorted double copy per percentile.
  std::vector<float> valid;
  valid.reserve(depth_m.size());
  for (float d : depth_m)
    if (valid_depth(d)) valid.push_back(d);
  r.valid_pixels = static_cast<int64_t>(valid.size());
  if (o.max_depth_m > 0.0) {
    r.lo_m = 0.0;
    r.hi_m = o.max_depth_m;
  } else if (!valid.empty()) {
    r.lo_m = percentile_in_place(valid, o.low_percentile);
    r.hi_m = percentile_in_place(valid, o.high_percentile);
  }
  return r;
}

std::array<uint8_t, 3> colormap_rgb(DepthColormap colormap, int level) {
  if (level < 0 || level > 255)
    throw Error(ErrorKind::InvalidArgument, "colormap_rgb: level " + std::to_string(level) + " is not in 0..255");
  cv::Mat l(1, 1, CV_8UC1, cv::Scalar(level)), bgr;
  cv::applyColorMap(l, bgr, cv_colormap(colormap));
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[2], c[1], c[0]};
}

RgbImage colourise_depth(const std::vector<float>& depth_m, int width, int height,
                         const DepthPreviewOptions& options, DepthPreviewRange* used) {
  return rgb_from_bgr_mat(colourise_bgr(depth_m, width, height, options, used, ""));
}

DepthPreviewRange write_depth_preview_png(const std::string& path, const std::vector<float>& depth_m,
                                          int width, int height, const DepthPreviewOptions& options) {
  DepthPreviewRange range;
  write_png(path, colourise_bgr(depth_m, width, height, options, &range, path));
  return range;
}

}  // namespace pagc::output
