#include "panorama/output/depth_png.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "base/error.h"
#include "panorama/output/grid_check.h"
#include "panorama/output/png_file.h"

namespace pagc::output {

namespace {

void check_scale(const std::string& path, double units_per_metre) {
  if (!(units_per_metre > 0.0) || !std::isfinite(units_per_metre))
    throw Error(ErrorKind::InvalidArgument, (path.empty() ? "depth PNG" : "depth PNG '" + path + "'") + ": units_per_metre " +
                                                std::to_string(units_per_metre) + " must be finite and > 0");
}

}  // namespace

std::vector<uint16_t> depth_to_u16(const std::vector<float>& depth_m, int width, int height,
                                   const DepthPngOptions& options) {
  require_grid("depth PNG", "", depth_m.size(), width, height);
  check_scale("", options.units_per_metre);
  std::vector<uint16_t> out(depth_m.size());
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const double d = depth_m[i];
    if (!std::isfinite(d) || d <= 0.0) {
      out[i] = 0;
      continue;
    }
    const double v = std::floor(d * options.units_per_metre + 0.5);
    out[i] = static_cast<uint16_t>(v < 1.0 ? 1.0 : v > 65535.0 ? 65535.0 : v);
  }
  return out;
}

void write_depth_png(const std::string& path, const std::vector<float>& depth_m, int width, int height,
                     const DepthPngOptions& options) {
  require_grid("depth PNG", path, depth_m.size(), width, height);
  check_scale(path, options.units_per_metre);
  std::vector<uint16_t> v = depth_to_u16(depth_m, width, height, options);
  write_png(path, cv::Mat(height, width, CV_16UC1, v.data()));
}

}  // namespace pagc::output
