#pragma once
// Per-pixel depth of the enclosed room (docs/spec/GEOMETRY.md §3.4): the prism over the floor plan between
// the ceiling plane y_c = −h_u and the floor plane y_c = +h_c, seen from the camera.
//
//   s = sin φ(y), c = cos φ(y)
//   D_wall = ρ(x)/c,  D_flr = h_c/s if s > 0 else +∞,  D_ceil = h_u(x)/(−s) if s < 0 else +∞
//   D = min(D_wall, D_flr, D_ceil); label floor/ceiling only when strictly smaller than D_wall.
#include <cstdint>
#include <limits>
#include <vector>

#include "panorama/geometry/conventions.h"

namespace pagc::geometry {

enum class SurfaceLabel : uint8_t { Wall = 0, Floor = 1, Ceiling = 2 };

struct PrismDepth {
  int width = 0, height = 0;
  std::vector<double> depth;          // H×W row-major; +∞ where ρ(x) = +∞ and the wall wins
  std::vector<SurfaceLabel> label;    // H×W
  double at(int y, int x) const { return depth[static_cast<size_t>(y) * width + x]; }
};

// rho and ceiling_per_column have W entries; ceiling_per_column may be empty (then h_u is used).
PrismDepth render_prism_depth(const std::vector<double>& rho, double h_c, double h_u,
                              const std::vector<double>& ceiling_per_column, int height);
PrismDepth render_prism_depth(const std::vector<double>& rho, double h_c, double h_u, int height);

// One pixel of the min-form, with the row's sin/cos given (the formula the GPU reproduces).
inline double prism_pixel_depth(double rho, double h_c, double h_u, double s, double c,
                                SurfaceLabel* label) {
  const double inf = std::numeric_limits<double>::infinity();
  const double d_wall = rho / c;
  const double d_flr = s > 0.0 ? h_c / s : inf;
  const double d_ceil = s < 0.0 ? h_u / (-s) : inf;
  double d = d_wall;
  SurfaceLabel l = SurfaceLabel::Wall;
  if (d_flr < d) { d = d_flr; l = SurfaceLabel::Floor; }
  if (d_ceil < d) { d = d_ceil; l = SurfaceLabel::Ceiling; }
  if (label) *label = l;
  return d;
}

}  // namespace pagc::geometry
