#include "panorama/resample/sample_grid.h"

#include <string>

#include "base/error.h"

namespace pagc::resample {

SampleGrid scaled_grid(int src_width, int src_height, int width, int height) {
  if (src_width <= 0 || src_height <= 0 || width <= 0 || height <= 0)
    throw Error(ErrorKind::InvalidArgument, "resample: bad grid sizes " + std::to_string(src_width) + "x" +
                                                std::to_string(src_height) + " -> " + std::to_string(width) + "x" +
                                                std::to_string(height));
  SampleGrid g;
  g.width = width;
  g.height = height;
  g.src_width = src_width;
  g.src_height = src_height;
  g.src_x.resize(width);
  g.src_y.resize(height);
  for (int x = 0; x < width; ++x) g.src_x[x] = (x + 0.5) * src_width / width - 0.5;
  for (int y = 0; y < height; ++y) g.src_y[y] = (y + 0.5) * src_height / height - 0.5;
  return g;
}

}  // namespace pagc::resample
