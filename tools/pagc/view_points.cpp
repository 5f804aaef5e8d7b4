#include "tools/pagc/view_points.h"

#include <cmath>

#include "panorama/geometry/conventions.h"
#include "tools/pagc/exit_codes.h"

namespace pagc::cli {

int point_stride(int width, int height, std::int64_t max_points) {
  const std::int64_t cap = max_points < 1 ? 1 : max_points;
  int s = 1;
  while ((std::int64_t(width + s - 1) / s) * ((height + s - 1) / s) > cap) ++s;
  return s;
}

ViewPoints make_view_points(const std::vector<float>& depth, int width, int height, const RgbImage& colors,
                            std::int64_t max_points, double rows_vfov_deg) {
  if (depth.size() != std::size_t(width) * height || colors.width != width || colors.height != height ||
      colors.rgb.size() != depth.size() * 3)
    throw CliError(kInternal, "point cloud: depth and colour grids differ");
  ViewPoints p;
  p.stride = point_stride(width, height, max_points);
  if (!(rows_vfov_deg > 0.0 && rows_vfov_deg <= 180.0))
    throw CliError(kBadInput, "point cloud: the rows' vertical field of view must be in (0, 180] degrees");
  auto trig = geometry::make_trig_tables(width, height);  // the same double tables as the PLY
  if (rows_vfov_deg < 180.0) {
    // A band: row y at latitude ((y + ½)/H − ½)·vfov, the whole-panorama rule scaled.
    const double band = rows_vfov_deg * M_PI / 180.0;
    for (int y = 0; y < height; ++y) {
      const double ph = ((y + 0.5) / height - 0.5) * band;
      trig.sin_phi[y] = std::sin(ph);
      trig.cos_phi[y] = std::cos(ph);
    }
  }
  for (int y = 0; y < height; y += p.stride)
    for (int x = 0; x < width; x += p.stride) {
      const std::size_t i = std::size_t(y) * width + x;
      const double d = depth[i];
      if (!std::isfinite(d) || d <= 0.0) continue;
      p.positions.push_back(float(d * trig.cos_phi[y] * trig.sin_theta[x]));
      p.positions.push_back(float(d * trig.sin_phi[y]));
      p.positions.push_back(float(d * trig.cos_phi[y] * trig.cos_theta[x]));
      for (int c = 0; c < 3; ++c) p.colors.push_back(colors.rgb[3 * i + c]);
      ++p.count;
    }
  return p;
}

}  // namespace pagc::cli
