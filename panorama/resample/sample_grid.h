#pragma once
// Where each pixel of an output grid falls on a (smaller) source grid, for resampling the
// network's model-size outputs to another size. Separable: column X of the output samples the
// continuous source column src_x[X] and row Y the continuous source row src_y[Y], in index
// coordinates (pixel i's centre at i, docs/spec/GEOMETRY.md §1.1). Source columns are periodic (the seam:
// column −0.3 lies between W−1 and 0); source rows are clamped to [0, H−1].
#include <vector>

namespace pagc::resample {

struct SampleGrid {
  int width = 0, height = 0;          // the output grid
  int src_width = 0, src_height = 0;  // the source grid
  std::vector<double> src_x;          // width entries
  std::vector<double> src_y;          // height entries
};

// Same field of view, other size: pixel centres map to pixel centres, x_s = (X + ½)·w/W − ½ (and
// the same in y), which keeps θ(X) = θ(x_s) and φ(Y) = φ(y_s) exactly. Throws Error(InvalidArgument)
// on a non-positive size.
SampleGrid scaled_grid(int src_width, int src_height, int width, int height);

}  // namespace pagc::resample
