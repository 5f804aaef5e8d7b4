#include "panorama/resample/bilinear_upsample.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::resample {

std::vector<float> upsample_bilinear(const std::vector<float>& src, const SampleGrid& g) {
  const int sw = g.src_width, sh = g.src_height;
  if (sw <= 0 || sh <= 0 || src.size() != size_t(sw) * sh || g.src_x.size() != size_t(g.width) ||
      g.src_y.size() != size_t(g.height))
    throw Error(ErrorKind::InvalidArgument, "upsample_bilinear: " + std::to_string(src.size()) +
                                                " values for a " + std::to_string(sw) + "x" + std::to_string(sh) +
                                                " source grid");
  std::vector<int> x0(g.width), x1(g.width);
  std::vector<float> fx(g.width);
  for (int x = 0; x < g.width; ++x) {
    const double f = std::floor(g.src_x[x]);
    x0[x] = geometry::wrap_column(static_cast<int>(f), sw);
    x1[x] = geometry::wrap_column(static_cast<int>(f) + 1, sw);
    fx[x] = static_cast<float>(g.src_x[x] - f);
  }
  std::vector<float> out(size_t(g.width) * g.height);
  for (int y = 0; y < g.height; ++y) {
    const double yc = std::clamp(g.src_y[y], 0.0, double(sh - 1));
    const int y0 = std::min(static_cast<int>(yc), sh - 1), y1 = std::min(y0 + 1, sh - 1);
    const float fy = static_cast<float>(yc - y0);
    const float* r0 = src.data() + size_t(y0) * sw;
    const float* r1 = src.data() + size_t(y1) * sw;
    float* o = out.data() + size_t(y) * g.width;
    for (int x = 0; x < g.width; ++x) {
      const float top = r0[x0[x]] + fx[x] * (r0[x1[x]] - r0[x0[x]]);
      const float bot = r1[x0[x]] + fx[x] * (r1[x1[x]] - r1[x0[x]]);
      o[x] = top + fy * (bot - top);
    }
  }
  return out;
}

}  // namespace pagc::resample
