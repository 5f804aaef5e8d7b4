#include "synth/panorama_blur.h"

#include <algorithm>
#include <cmath>

#include "panorama/geometry/conventions.h"

namespace pagc::synth {
namespace {

constexpr double kMinSigmaPx = 0.25;

// dst[i] += k·src[i]: one tap of a 1-D filter over a whole row (the buffers never overlap; saying
// so lets the compiler vectorise).
void add_scaled(float* __restrict dst, const float* __restrict src, float k, int n) {
  for (int i = 0; i < n; ++i) dst[i] += k * src[i];
}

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

// In place, with scratch for 3r + 1 rows: the rows continued across each pole and a ring of the
// original values of the rows already overwritten (a fresh image per pass would cost more in
// first-touch page faults than the filter itself).
void blur_vertical(FloatRgbImage& img, double sigma) {
  const int w = img.width, h = img.height, stride = 3 * w;
  const int radius = std::min(static_cast<int>(std::ceil(3.0 * sigma)), h);
  const std::vector<float> k = gaussian_kernel(sigma, radius);
  std::vector<float> top(static_cast<size_t>(radius) * stride), bottom(top.size());
  for (int j = 0; j < radius; ++j) {
    copy_row_across_pole(img, j - radius, top.data() + static_cast<size_t>(j) * stride);  // rows −r..−1
    copy_row_across_pole(img, h + j, bottom.data() + static_cast<size_t>(j) * stride);    // rows H..H+r−1
  }
  std::vector<float> ring(static_cast<size_t>(radius + 1) * stride), acc(stride);
  auto ring_row = [&](int y) { return ring.data() + static_cast<size_t>(y % (radius + 1)) * stride; };
  for (int y = 0; y < h; ++y) {
    std::copy(img.row(y), img.row(y) + stride, ring_row(y));  // row y's original, before it is overwritten
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int t = -radius; t <= radius; ++t) {
      const int yy = y + t;
      const float* src = yy < 0    ? top.data() + static_cast<size_t>(yy + radius) * stride
                         : yy >= h ? bottom.data() + static_cast<size_t>(yy - h) * stride
                         : yy <= y ? ring_row(yy)
                                   : img.row(yy);
      add_scaled(acc.data(), src, k[t + radius], stride);
    }
    std::copy(acc.begin(), acc.end(), img.row(y));
  }
}

void blur_horizontal(FloatRgbImage& img, double sigma) {
  const int w = img.width, h = img.height;
  std::vector<float> padded, acc(3 * static_cast<size_t>(w));
  for (int y = 0; y < h; ++y) {
    const double sx = sigma / std::max(std::cos(geometry::latitude(y, h)), 0.25);
    const int radius = std::min(static_cast<int>(std::ceil(3.0 * sx)), w / 2);
    const std::vector<float> k = gaussian_kernel(sx, radius);
    float* s = img.row(y);
    // The row with `radius` pixels of wrap-around on each side.
    padded.resize(3 * static_cast<size_t>(w + 2 * radius));
    std::copy(s + 3 * (w - radius), s + 3 * w, padded.begin());
    std::copy(s, s + 3 * w, padded.begin() + 3 * radius);
    std::copy(s, s + 3 * radius, padded.begin() + 3 * (w + radius));
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int t = 0; t <= 2 * radius; ++t) add_scaled(acc.data(), padded.data() + 3 * t, k[t], 3 * w);
    std::copy(acc.begin(), acc.end(), s);
  }
}

}  // namespace

void blur_panorama(FloatRgbImage& img, double sigma_deg, double* sigma_px) {
  const double sigma = sigma_deg * img.height / 180.0;
  if (sigma_px) *sigma_px = sigma < kMinSigmaPx ? 0.0 : sigma;
  if (sigma < kMinSigmaPx) return;
  blur_vertical(img, sigma);
  blur_horizontal(img, sigma);
}

}  // namespace pagc::synth
