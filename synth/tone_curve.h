#pragma once
// The camera's tone curve, linear light → display value in [0, 1]:
//   t = x·(1 + x/W²)/(1 + x)          extended Reinhard shoulder, t(W) = 1; x ≥ W clips to 1
//   e = sRGB encoding of t            (IEC 61966-2-1: 12.92·t below 0.0031308, else 1.055·t^(1/2.4) − 0.055)
//   y = (1 − c)·e + c·e²(3 − 2e)      S-curve (smoothstep blend): more contrast in the mid-tones,
//                                     0 and 1 fixed, monotone for c in [0, 1]
// W is the white point: everything at or above it is 255 in the output (blown-out windows,
// lamps, sunlit walls), as in a real photo.
#include <vector>

namespace pagc::synth {

double tone_curve(double x, double white_point, double contrast);

// The curve tabulated on [0, W] (8192 intervals, linear interpolation: within 1e-4 of
// tone_curve), for the per-pixel pass.
class ToneCurveTable {
 public:
  ToneCurveTable(double white_point, double contrast);
  float operator()(float x) const {
    if (!(x > 0.0f)) return 0.0f;  // also NaN
    const float u = x * scale_;
    if (u >= static_cast<float>(kIntervals)) return 1.0f;
    const int i = static_cast<int>(u);
    return table_[i] + (u - static_cast<float>(i)) * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kIntervals = 8192;
  float scale_;
  std::vector<float> table_;
};

}  // namespace pagc::synth
