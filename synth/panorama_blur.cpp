#include "synth/panorama_blur.h"

#include <algorithm>
#include <cmath>

#include "panorama/geometry/conventions.h"

namespace pagc::synth {
namespace {

constexpr double kMinSigmaPx = 0.25;

std::vector<float> gaussian_kernel(double sigma, int radius) {
  std::vector<float> k(2 * radius + 1);
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) sum += std::exp(-0.5 * t * t / (sigma * sigma));
  for (int t = -radius; t <= radius; ++t)
    k[t + radius] = static_cast<float>(std::exp(-0.5 * t * t / (sigma * sigma)) / sum);
  return k;
}

// Row y of the sphere for y outside [0, H): mirrored across the pole, the row read from column
// x + W/2 (a rotation by half a turn).
void copy_row_across_pole(const FloatRgbImage& in, int y, float* dst) {
  const int w = in.width, h = in.height;
  const int src = y < 0 ? -y - 1 : 2 * h - 1 - y;
  const float* s = in.row(std::clamp(src, 0, h - 1));
  for (int x = 0; x < w; ++x)
    for (int c = 0; c < 3; ++c) dst[3 * x + c] = s[3 * ((x + w / 2) % w) + c];
}

FloatRgbImage blur_vertical(const FloatRgbImage& in, double sigma) {
  const int w = in.width, h = in.height, stride = 3 * w;
  const int radius = std::min(static_cast<int>(std::ceil(3.0 * sigma)), h);
  const std::vector<float> k = gaussian_kernel(sigma, radius);
  // The image with `radius` rows continued across each pole.
  std::vector<float> ext(static_cast<size_t>(h + 2 * radius) * stride);
  for (int j = 0; j < radius; ++j) {
    copy_row_across_pole(in, j - radius, ext.data() + static_cast<size_t>(j) * stride);
    copy_row_across_pole(in, h + j, ext.data() + static_cast<size_t>(h + radius + j) * stride);
  }
  std::copy(in.rgb.begin(), in.rgb.end(), ext.begin() + static_cast<size_t>(radius) * stride);
  FloatRgbImage out(w, h);
  for (int y = 0; y < h; ++y) {
    float* o = out.row(y);
    for (int t = 0; t <= 2 * radius; ++t) {
      const float* s = ext.data() + static_cast<size_t>(y + t) * stride;
      const float kt = k[t];
      for (int i = 0; i < stride; ++i) o[i] += kt * s[i];
    }
  }
  return out;
}

FloatRgbImage blur_horizontal(const FloatRgbImage& in, double sigma) {
  const int w = in.width, h = in.height;
  FloatRgbImage out(w, h);
  std::vector<float> padded;
  for (int y = 0; y < h; ++y) {
    const double sx = sigma / std::max(std::cos(geometry::latitude(y, h)), 0.25);
    const int radius = std::min(static_cast<int>(std::ceil(3.0 * sx)), w / 2);
    const std::vector<float> k = gaussian_kernel(sx, radius);
    const float* s = in.row(y);
    padded.resize(3 * static_cast<size_t>(w + 2 * radius));
    for (int x = -radius; x < w + radius; ++x)
      for (int c = 0; c < 3; ++c) padded[3 * (x + radius) + c] = s[3 * (((x % w) + w) % w) + c];
    float* o = out.row(y);
    for (int t = 0; t <= 2 * radius; ++t) {
      const float* p = padded.data() + 3 * t;
      const float kt = k[t];
      for (int i = 0; i < 3 * w; ++i) o[i] += kt * p[i];
    }
  }
  return out;
}

}  // namespace

FloatRgbImage blur_panorama(const FloatRgbImage& in, double sigma_deg, double* sigma_px) {
  const double sigma = sigma_deg * in.height / 180.0;
  if (sigma_px) *sigma_px = sigma < kMinSigmaPx ? 0.0 : sigma;
  if (sigma < kMinSigmaPx) return in;
  return blur_horizontal(blur_vertical(in, sigma), sigma);
}

}  // namespace pagc::synth
