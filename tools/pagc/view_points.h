#pragma once
// The point cloud of the `pagc view` page: the depth map subsampled on a regular pixel grid so the
// page stays small and fast, each point P = D·d(θ(x), φ(y)) in the camera frame of docs/spec/GEOMETRY.md
// §1.2 (x right, y DOWN, z forward; metres), as in panorama/output/point_cloud_ply.h.
#include <cstdint>
#include <vector>

#include "panorama/image_input.h"

namespace pagc::cli {

struct ViewPoints {
  int stride = 1;                  // every stride-th pixel in x and y
  std::int64_t count = 0;          // pixels with finite D > 0 among those sampled
  std::vector<float> positions;    // 3·count, x y z
  std::vector<std::uint8_t> colors;  // 3·count, RGB of `colors` at the same pixel
};

// The smallest stride ≥ 1 that samples at most max_points pixels of a width×height grid.
int point_stride(int width, int height, std::int64_t max_points);

// depth: height×width metres, row-major; colors: the same size (CliError(kInternal) otherwise).
// rows_vfov_deg: the latitude range the rows cover, centred on the horizon: 180 for a whole
// panorama, less for the band of a `--vfov` partial panorama written at its own size.
ViewPoints make_view_points(const std::vector<float>& depth, int width, int height, const RgbImage& colors,
                            std::int64_t max_points, double rows_vfov_deg = 180.0);

}  // namespace pagc::cli
