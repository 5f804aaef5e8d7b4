#include "metrics/camera_height_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pagc::metrics {

void CameraHeightErrorAccumulator::add(double h, double h_gt) {
  if (!std::isfinite(h) || !std::isfinite(h_gt)) {
    ++skipped_;
    return;
  }
  const double e = std::abs(h - h_gt);
  sum_ += e;
  max_ = std::max(max_, e);
  ++n_;
}

double CameraHeightErrorAccumulator::mean_abs_error() const {
  return n_ ? sum_ / static_cast<double>(n_) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace pagc::metrics
