#include "panorama/output/mask_png.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "panorama/geometry/conventions.h"
#include "panorama/output/grid_check.h"
#include "panorama/output/png_file.h"

namespace pagc::output {

namespace {

template <class F>
void write_levels(const std::string& what, const std::string& path, const std::vector<float>& v, int width,
                  int height, F to_p) {
  require_grid(what, path, v.size(), width, height);
  cv::Mat m(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) row[x] = probability_level(to_p(v[static_cast<size_t>(y) * width + x]));
  }
  write_png(path, m);
}

}  // namespace

uint8_t probability_level(double p) {
  if (std::isnan(p)) return 0;
  p = p < 0.0 ? 0.0 : p > 1.0 ? 1.0 : p;
  return static_cast<uint8_t>(std::floor(255.0 * p + 0.5));
}

void write_probability_png(const std::string& path, const std::vector<float>& probability, int width,
                           int height) {
  write_levels("probability PNG", path, probability, width, height, [](float p) { return double(p); });
}

void write_logit_png(const std::string& path, const std::vector<float>& logits, int width, int height) {
  write_levels("mask PNG", path, logits, width, height,
               [](float z) { return std::isnan(z) ? z : geometry::sigmoid(z); });
}

}  // namespace pagc::output
