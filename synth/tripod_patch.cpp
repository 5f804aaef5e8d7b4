#include "synth/tripod_patch.h"

#include <algorithm>
#include <cmath>

#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

void smear(FloatRgbImage& img, int y0) {
  const int w = img.width, h = img.height;
  // The row above the patch (or row 0 if the patch were the whole image), as prefix sums for
  // box blurs that wrap at θ = ±π.
  const float* src = img.row(std::max(y0 - 1, 0));
  std::vector<double> prefix(3 * static_cast<size_t>(3 * w + 1), 0.0);  // three turns
  for (int x = 0; x < 3 * w; ++x)
    for (int c = 0; c < 3; ++c) prefix[3 * (x + 1) + c] = prefix[3 * x + c] + src[3 * (x % w) + c];
  double mean[3];
  for (int c = 0; c < 3; ++c) mean[c] = prefix[3 * w + c] / w;
  for (int y = y0; y < h; ++y) {
    const double t = (y - y0 + 1.0) / (h - y0);  // (0, 1]: 1 at the nadir row
    const int radius = std::min(w / 2 - 1, 1 + static_cast<int>(t * w / 8.0));
    const double fade = t * t;
    float* o = img.row(y);
    for (int x = 0; x < w; ++x) {
      const int lo = x - radius + w, hi = x + radius + 1 + w;  // the middle turn: 0 ≤ lo < hi ≤ 3w
      for (int c = 0; c < 3; ++c) {
        const double box = (prefix[3 * hi + c] - prefix[3 * lo + c]) / (2 * radius + 1);
        o[3 * x + c] = static_cast<float>((1.0 - fade) * box + fade * mean[c]);
      }
    }
  }
}

void disc(FloatRgbImage& img, int y0, const std::array<double, 3>& colour) {
  const int w = img.width, h = img.height;
  const int feather = std::max(1, static_cast<int>(std::lround(0.01 * h)));
  for (int y = std::max(0, y0 - feather); y < h; ++y) {
    const float a = y >= y0 ? 1.0f : static_cast<float>(y - (y0 - feather) + 1) / (feather + 1);
    float* o = img.row(y);
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) o[3 * x + c] = (1.0f - a) * o[3 * x + c] + a * static_cast<float>(colour[c]);
  }
}

void logo(FloatRgbImage& img, int y0, const CameraModel& m) {
  const int w = img.width, h = img.height;
  const uint64_t key = mix64(m.seed ^ 0x6C6F676FULL);  // "logo"
  constexpr int kGlyphs = 24, kGlyphCols = 3, kGlyphRows = 2;
  for (int y = y0; y < h; ++y) {
    const double rho = (h - (y + 0.5)) / (h - y0);  // distance from the nadir, 1 at the disc's edge
    float* o = img.row(y);
    for (int x = 0; x < w; ++x) {
      bool accent = rho < 0.18 || (rho > 0.78 && rho < 0.9);
      if (rho > 0.35 && rho < 0.6) {  // glyph band: 24 glyphs of 3×2 cells around the disc
        const double u = (x + 0.5) / w * kGlyphs;
        const int g = static_cast<int>(u);
        const int col = static_cast<int>((u - g) * (kGlyphCols + 1));  // the last column is a gap
        const int row = std::min(kGlyphRows - 1, static_cast<int>((rho - 0.35) / 0.25 * kGlyphRows));
        if (col < kGlyphCols) accent = (mix64(key + 0x9E3779B97F4A7C15ULL * g) >> (row * kGlyphCols + col)) & 1;
      }
      const std::array<double, 3>& c = accent ? m.tripod_accent : m.tripod_colour;
      for (int k = 0; k < 3; ++k) o[3 * x + k] = static_cast<float>(c[k]);
    }
  }
}

}  // namespace

int tripod_first_row(const CameraModel& m, int height) {
  if (m.tripod == TripodPatchKind::None) return -1;
  const int rows = std::clamp(static_cast<int>(std::lround(m.tripod_fraction * height)), 1, height);
  return height - rows;
}

int apply_tripod_patch(FloatRgbImage& img, const CameraModel& m) {
  const int y0 = tripod_first_row(m, img.height);
  switch (m.tripod) {
    case TripodPatchKind::None: break;
    case TripodPatchKind::Smear: smear(img, y0); break;
    case TripodPatchKind::Disc: disc(img, y0, m.tripod_colour); break;
    case TripodPatchKind::Logo: logo(img, y0, m); break;
  }
  return y0;
}

}  // namespace pagc::synth
