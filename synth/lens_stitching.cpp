#include "synth/lens_stitching.h"

#include <algorithm>
#include <cmath>

#include "panorama/geometry/conventions.h"

namespace pagc::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sector(const CameraModel& m) { return 2.0 * kPi / m.lenses; }
double first_seam(const CameraModel& m) { return m.first_seam_deg * kPi / 180.0; }

// θ − s0 wrapped to [0, 2π).
double from_first_seam(const CameraModel& m, double theta) {
  double u = std::fmod(theta - first_seam(m), 2.0 * kPi);
  if (u < 0.0) u += 2.0 * kPi;
  return u;
}

// Which lenses a column takes, with what weights, and its cos(θ − axis) for each.
struct ColumnLenses {
  int own = 0, other = 0;
  float w_own = 1.0f;
  float cos_own = 1.0f, cos_other = 1.0f;
};

}  // namespace

int lens_of_longitude(const CameraModel& m, double theta) {
  return std::min(m.lenses - 1, static_cast<int>(from_first_seam(m, theta) / sector(m)));
}

double lens_axis_longitude(const CameraModel& m, int k) { return first_seam(m) + (k + 0.5) * sector(m); }

double lens_vignetting_gain(const CameraModel& m, int k, double theta, double phi) {
  return 1.0 - m.lens[k].vignetting * (1.0 - std::cos(phi) * std::cos(theta - lens_axis_longitude(m, k)));
}

FloatRgbImage stitch_lenses(const FloatRgbImage& in, const CameraModel& m, const std::array<double, 3>& channel_gain,
                            CameraApplied* applied) {
  const int w = in.width, h = in.height, n = m.lenses;
  const double blend = m.seam_blend_deg * kPi / 180.0;
  const int shift_x = static_cast<int>(std::lround(m.shift_x_deg * w / 360.0));
  const int shift_y = static_cast<int>(std::lround(m.shift_y_deg * h / 180.0));
  if (applied) {
    applied->shift_x_px = m.shifted_lens >= 0 ? shift_x : 0;
    applied->shift_y_px = m.shifted_lens >= 0 ? shift_y : 0;
    applied->seam_blend_px = m.seam_blend_deg * w / 360.0;
  }
  std::vector<ColumnLenses> cols(w);
  for (int x = 0; x < w; ++x) {
    const double theta = geometry::longitude(x, w);
    const double s = from_first_seam(m, theta);
    ColumnLenses& c = cols[x];
    c.own = c.other = std::min(n - 1, static_cast<int>(s / sector(m)));
    const double into = s - c.own * sector(m);  // distance past the sector's left seam
    if (into < blend) {
      c.other = (c.own + n - 1) % n;
      c.w_own = static_cast<float>(0.5 + 0.5 * into / blend);
    } else if (sector(m) - into < blend) {
      c.other = (c.own + 1) % n;
      c.w_own = static_cast<float>(0.5 + 0.5 * (sector(m) - into) / blend);
    }
    c.cos_own = static_cast<float>(std::cos(theta - lens_axis_longitude(m, c.own)));
    c.cos_other = static_cast<float>(std::cos(theta - lens_axis_longitude(m, c.other)));
  }
  std::vector<std::array<float, 3>> gain(n);
  std::vector<float> vig(n);
  for (int k = 0; k < n; ++k) {
    vig[k] = static_cast<float>(m.lens[k].vignetting);
    for (int ch = 0; ch < 3; ++ch)
      gain[k][ch] = static_cast<float>(channel_gain[ch] * m.lens[k].exposure * m.lens[k].colour[ch]);
  }
  std::vector<int> moved_column(w);  // where the misaligned lens reads column x
  for (int x = 0; x < w; ++x) moved_column[x] = ((x - shift_x) % w + w) % w;
  FloatRgbImage out(w, h);
  for (int y = 0; y < h; ++y) {
    const float cos_phi = static_cast<float>(std::cos(geometry::latitude(y, h)));
    const int y_shifted = std::clamp(y - shift_y, 0, h - 1);
    float* o = out.row(y);
    // The value lens k records at column x: its gains and vignetting on its (maybe moved) view.
    auto lens_value = [&](int k, int x, float cos_dtheta, float* v) {
      const bool moved = k == m.shifted_lens;
      const float* p = moved ? in.row(y_shifted) + 3 * moved_column[x] : in.row(y) + 3 * x;
      const float g = 1.0f - vig[k] * (1.0f - cos_phi * cos_dtheta);
      for (int ch = 0; ch < 3; ++ch) v[ch] = gain[k][ch] * g * p[ch];
    };
    for (int x = 0; x < w; ++x) {
      const ColumnLenses& c = cols[x];
      float a[3];
      lens_value(c.own, x, c.cos_own, a);
      if (c.other != c.own) {
        float b[3];
        lens_value(c.other, x, c.cos_other, b);
        for (int ch = 0; ch < 3; ++ch) a[ch] = c.w_own * a[ch] + (1.0f - c.w_own) * b[ch];
      }
      for (int ch = 0; ch < 3; ++ch) o[3 * x + ch] = a[ch];
    }
  }
  return out;
}

}  // namespace pagc::synth
