#include "synth/tone_curve.h"

#include <algorithm>
#include <cmath>

namespace pagc::synth {

double tone_curve(double x, double white_point, double contrast) {
  if (!(x > 0.0)) return 0.0;
  if (x >= white_point) return 1.0;
  const double t = std::min(1.0, x * (1.0 + x / (white_point * white_point)) / (1.0 + x));
  const double e = t <= 0.0031308 ? 12.92 * t : 1.055 * std::pow(t, 1.0 / 2.4) - 0.055;
  return std::clamp((1.0 - contrast) * e + contrast * e * e * (3.0 - 2.0 * e), 0.0, 1.0);
}

ToneCurveTable::ToneCurveTable(double white_point, double contrast)
    : scale_(static_cast<float>(kIntervals / white_point)), table_(kIntervals + 1) {
  for (int i = 0; i <= kIntervals; ++i) table_[i] = static_cast<float>(tone_curve(white_point * i / kIntervals, white_point, contrast));
  table_[kIntervals] = 1.0f;
}

}  // namespace pagc::synth
