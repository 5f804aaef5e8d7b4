#pragma once
// Camera-height error (docs/spec/GEOMETRY.md §6.1.4, Tab. VI): mean_i |h_c,i − h_c,i^GT| in metres.
#include <cstddef>

namespace pagc::metrics {

class CameraHeightErrorAccumulator {
 public:
  void add(double h, double h_gt);  // non-finite pairs are counted in skipped()
  double mean_abs_error() const;    // NaN when empty
  double max_abs_error() const { return max_; }
  size_t count() const { return n_; }
  size_t skipped() const { return skipped_; }

 private:
  double sum_ = 0.0, max_ = 0.0;
  size_t n_ = 0, skipped_ = 0;
};

}  // namespace pagc::metrics
