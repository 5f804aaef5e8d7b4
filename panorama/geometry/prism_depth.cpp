#include "panorama/geometry/prism_depth.h"

#include "base/error.h"

namespace pagc::geometry {

PrismDepth render_prism_depth(const std::vector<double>& rho, double h_c, double h_u,
                              const std::vector<double>& ceiling_per_column, int height) {
  const int width = static_cast<int>(rho.size());
  if (width <= 0 || height <= 0)
    throw Error(ErrorKind::InvalidArgument, "render_prism_depth: empty rho or height <= 0");
  if (!ceiling_per_column.empty() && static_cast<int>(ceiling_per_column.size()) != width)
    throw Error(ErrorKind::InvalidArgument,
                "render_prism_depth: ceiling_per_column must be empty or have W entries");
  const TrigTables trig = make_trig_tables(width, height);
  PrismDepth out;
  out.width = width;
  out.height = height;
  out.depth.resize(static_cast<size_t>(width) * height);
  out.label.resize(out.depth.size());
  for (int y = 0; y < height; ++y) {
    const double s = trig.sin_phi[y], c = trig.cos_phi[y];
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      const double hu = ceiling_per_column.empty() ? h_u : ceiling_per_column[x];
      out.depth[i] = prism_pixel_depth(rho[x], h_c, hu, s, c, &out.label[i]);
    }
  }
  return out;
}

PrismDepth render_prism_depth(const std::vector<double>& rho, double h_c, double h_u, int height) {
  return render_prism_depth(rho, h_c, h_u, {}, height);
}

}  // namespace pagc::geometry
