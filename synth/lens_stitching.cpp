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

// Which lenses a column takes (other = own away from the seams) and own's blend weight.
struct ColumnLenses {
  int own = 0, other = 0;
  double w_own = 1.0;
};

}  // namespace

int lens_of_longitude(const CameraModel& m, double theta) {
  return std::min(m.lenses - 1, static_cast<int>(from_first_seam(m, theta) / sector(m)));
}

double lens_axis_longitude(const CameraModel& m, int k) { return first_seam(m) + (k + 0.5) * sector(m); }

double lens_vignetting_gain(const CameraModel& m, int k, double theta, double phi) {
  return 1.0 - m.lens[k].vignetting * (1.0 - std::cos(phi) * std::cos(theta - lens_axis_longitude(m, k)));
}

void stitch_lenses(FloatRgbImage& img, const CameraModel& m, const std::array<double, 3>& channel_gain,
                   CameraApplied* applied) {
  const int w = img.width, h = img.height, n = m.lenses;
  const double blend = m.seam_blend_deg * kPi / 180.0;
  const int shift_x = static_cast<int>(std::lround(m.shift_x_deg * w / 360.0));
  const int shift_y = static_cast<int>(std::lround(m.shift_y_deg * h / 180.0));
  if (applied) {
    applied->shift_x_px = m.shifted_lens >= 0 ? shift_x : 0;
    applied->shift_y_px = m.shifted_lens >= 0 ? shift_y : 0;
    applied->seam_blend_px = m.seam_blend_deg * w / 360.0;
  }
  // A lens's contribution to a column is weight · gain[c] · (1 − v + v·cos Δθ·cos φ) · input:
  // (A + B·cos φ)·input with A, B per column and channel. Lenses that see the pixel itself add into
  // (A, B); the misaligned lens, which sees another pixel, into (C, D) and is summed separately
  // over the few columns it touches, so the common loop stays a plain multiply-add.
  std::vector<float> a(3 * static_cast<size_t>(w), 0.0f), b(a.size(), 0.0f), c(a.size(), 0.0f), d(a.size(), 0.0f);
  std::vector<int> moved_columns;
  for (int x = 0; x < w; ++x) {
    const double theta = geometry::longitude(x, w);
    const double s = from_first_seam(m, theta);
    ColumnLenses col;
    col.own = col.other = std::min(n - 1, static_cast<int>(s / sector(m)));
    const double into = s - col.own * sector(m);  // distance past the sector's left seam
    if (into < blend) {
      col.other = (col.own + n - 1) % n;
      col.w_own = 0.5 + 0.5 * into / blend;
    } else if (sector(m) - into < blend) {
      col.other = (col.own + 1) % n;
      col.w_own = 0.5 + 0.5 * (sector(m) - into) / blend;
    }
    bool moved = false;
    auto add = [&](int k, double weight) {
      const double v = m.lens[k].vignetting, cos_dtheta = std::cos(theta - lens_axis_longitude(m, k));
      const bool is_moved = k == m.shifted_lens;
      moved |= is_moved;
      for (int ch = 0; ch < 3; ++ch) {
        const double g = weight * channel_gain[ch] * m.lens[k].exposure * m.lens[k].colour[ch];
        (is_moved ? c : a)[3 * x + ch] += static_cast<float>(g * (1.0 - v));
        (is_moved ? d : b)[3 * x + ch] += static_cast<float>(g * v * cos_dtheta);
      }
    };
    add(col.own, col.other == col.own ? 1.0 : col.w_own);
    if (col.other != col.own) add(col.other, 1.0 - col.w_own);
    if (moved) moved_columns.push_back(x);
  }
  std::vector<int> moved_source(w);  // where the misaligned lens reads column x
  for (int x = 0; x < w; ++x) moved_source[x] = ((x - shift_x) % w + w) % w;
  // In place, rows top to bottom. The misaligned lens reads row y − shift_y: rows above y are
  // already overwritten, so the originals of the last |shift_y| + 1 rows (row y's included, which
  // is overwritten while it is read) are kept in a ring; rows below y are still original.
  const int ring_rows = std::abs(shift_y) + 1;
  std::vector<float> ring(static_cast<size_t>(ring_rows) * 3 * w);
  auto original = [&](int y) { return ring.data() + static_cast<size_t>(y % ring_rows) * 3 * w; };
  for (int y = 0; y < h; ++y) {
    const float cos_phi = static_cast<float>(std::cos(geometry::latitude(y, h)));
    float* o = img.row(y);
    std::copy(o, o + 3 * w, original(y));
    const float* src = original(y);
    for (int i = 0; i < 3 * w; ++i) o[i] = (a[i] + b[i] * cos_phi) * src[i];
    const int moved_y = std::clamp(y - shift_y, 0, h - 1);
    const float* moved_row = moved_y <= y ? original(moved_y) : img.row(moved_y);
    for (int x : moved_columns)
      for (int ch = 0; ch < 3; ++ch)
        o[3 * x + ch] += (c[3 * x + ch] + d[3 * x + ch] * cos_phi) * moved_row[3 * moved_source[x] + ch];
  }
}

}  // namespace pagc::synth
