#include "panorama/output/depth_mesh.h"

#include <cmath>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "panorama/output/grid_check.h"

namespace pagc::output {

namespace {

struct GridVertex {
  int index = -1;  // into the mesh's positions; −1: not a vertex
  Eigen::Vector3d p, d;  // position, unit ray
  double depth = 0.0;
};

// The depth-jump test of one edge (depth_mesh.h).
bool edge_ok(const GridVertex& a, const GridVertex& b, double k) {
  return (a.p - b.p).norm() <= k * (a.d - b.d).norm() * std::min(a.depth, b.depth);
}

}  // namespace

geometry::TriangleMesh build_depth_mesh(const std::vector<float>& depth_m, const RgbImage& image,
                                        const DepthMeshOptions& o) {
  if (image.rgb.size() % 3 != 0)
    throw Error(ErrorKind::InvalidArgument, "depth mesh: the RGB buffer is not a multiple of 3 bytes");
  require_grid("depth mesh (image)", "", image.rgb.size() / 3, image.width, image.height);
  require_grid("depth mesh (depth)", "", depth_m.size(), image.width, image.height);
  if (o.stride < 1) throw Error(ErrorKind::InvalidArgument, "depth mesh: stride must be >= 1");
  if (!(o.max_edge_stretch > 0.0))
    throw Error(ErrorKind::InvalidArgument, "depth mesh: max_edge_stretch must be > 0");
  if (!(o.mask.zenith_deg >= 0.0 && o.mask.zenith_deg < 180.0 && o.mask.nadir_deg >= 0.0 && o.mask.nadir_deg < 180.0))
    throw Error(ErrorKind::InvalidArgument, "depth mesh: pole mask angles must be in [0, 180) degrees");

  const int W = image.width, H = image.height, s = o.stride;
  const int nx = (W + s - 1) / s, ny = (H + s - 1) / s;
  const geometry::TrigTables t = geometry::make_trig_tables(W, H);
  geometry::TriangleMesh mesh;
  std::vector<GridVertex> grid(static_cast<size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy) {
    const int y = iy * s;
    const double phi = geometry::latitude(y, H);
    if (o.mask.masks(phi)) continue;
    for (int ix = 0; ix < nx; ++ix) {
      const int x = ix * s;
      const size_t i = static_cast<size_t>(y) * W + x;
      const float d = depth_m[i];
      if (!(std::isfinite(d) && d > 0.0f)) continue;
      GridVertex& g = grid[static_cast<size_t>(iy) * nx + ix];
      g.d = {t.cos_phi[y] * t.sin_theta[x], t.sin_phi[y], t.cos_phi[y] * t.cos_theta[x]};
      g.depth = d;
      g.p = g.depth * g.d;
      g.index = static_cast<int>(mesh.positions.size());
      mesh.positions.push_back(g.p.cast<float>());
      mesh.colours.push_back({image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]});
    }
  }
  // Texture coordinates: one per grid sample plus a u > 1 copy of column 0 (seam faces).
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix <= nx; ++ix)
      mesh.uvs.emplace_back(static_cast<float>((ix * s + 0.5) / W), static_cast<float>(1.0 - (iy * s + 0.5) / H));
  const auto uv_of = [&](int iy, int ix) { return iy * (nx + 1) + ix; };
  const auto at = [&](int iy, int ix) -> const GridVertex& { return grid[static_cast<size_t>(iy) * nx + (ix % nx)]; };
  const double k = o.max_edge_stretch;
  const auto add = [&](const GridVertex& a, int ta, const GridVertex& b, int tb, const GridVertex& c, int tc) {
    if (a.index < 0 || b.index < 0 || c.index < 0) return;
    if (!edge_ok(a, b, k) || !edge_ok(b, c, k) || !edge_ok(c, a, k)) return;
    mesh.faces.push_back({{a.index, b.index, c.index}, {ta, tb, tc}});
  };
  for (int iy = 0; iy + 1 < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      // a b      (a, c, b) and (b, c, d): counter-clockwise seen from the camera
      // c d
      const GridVertex &a = at(iy, ix), &b = at(iy, ix + 1), &c = at(iy + 1, ix), &d = at(iy + 1, ix + 1);
      add(a, uv_of(iy, ix), c, uv_of(iy + 1, ix), b, uv_of(iy, ix + 1));
      add(b, uv_of(iy, ix + 1), c, uv_of(iy + 1, ix), d, uv_of(iy + 1, ix + 1));
    }
  // Pole caps: a vertex on the axis at the outermost row's mean depth, fanned to that row.
  const auto cap = [&](int iy, double axis_y, float v_tex, bool top) {
    double sum = 0;
    int n = 0;
    uint32_t rgb[3] = {0, 0, 0};
    for (int ix = 0; ix < nx; ++ix) {
      const GridVertex& g = at(iy, ix);
      if (g.index < 0) continue;
      sum += g.depth;
      ++n;
      for (int c = 0; c < 3; ++c) rgb[c] += mesh.colours[g.index][c];
    }
    if (n == 0) return;
    GridVertex pole;
    pole.depth = sum / n;
    pole.d = {0.0, axis_y, 0.0};
    pole.p = pole.depth * pole.d;
    pole.index = static_cast<int>(mesh.positions.size());
    mesh.positions.push_back(pole.p.cast<float>());
    mesh.colours.push_back({static_cast<uint8_t>(rgb[0] / n), static_cast<uint8_t>(rgb[1] / n),
                            static_cast<uint8_t>(rgb[2] / n)});
    for (int ix = 0; ix < nx; ++ix) {
      const int tp = static_cast<int>(mesh.uvs.size());
      mesh.uvs.emplace_back(static_cast<float>(((ix + 0.5) * s + 0.5) / W), v_tex);
      const GridVertex &a = at(iy, ix), &b = at(iy, ix + 1);
      if (top)
        add(pole, tp, a, uv_of(iy, ix), b, uv_of(iy, ix + 1));
      else
        add(a, uv_of(iy, ix), pole, tp, b, uv_of(iy, ix + 1));
    }
  };
  if (o.mask.zenith_deg <= 0.0) cap(0, -1.0, 1.0f, true);
  if (o.mask.nadir_deg <= 0.0) cap(ny - 1, 1.0, 0.0f, false);
  return mesh;
}

}  // namespace pagc::output
