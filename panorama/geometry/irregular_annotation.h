#pragma once
// The irregular-region label of docs/spec/GEOMETRY.md §5.2 (annotation generation):
//   ir(p) = bg(p) ∧ valid(p) ∧ |D_b(p) − D(p)| > τ        (Absolute, default τ = 0.05 m)
//   ir(p) = bg(p) ∧ valid(p) ∧ |D_b(p) − D(p)|/D(p) > τ   (Relative option)
// bg: the background GT (wall/floor/ceiling); D: the GT depth; valid(p) = D finite ∧ D > 0;
// D_b: the GT background depth (GT layout, GT camera height, κ from the GT layout). A D_b that is
// not finite (no layout wall in that column) cannot explain the pixel: irregular when bg ∧ valid.
// Both signs count (openings and alcoves beyond the layout, structures in front of it).
#include <cstdint>
#include <vector>

namespace pagc::geometry {

enum class IrregularThreshold { Absolute, Relative };

struct IrregularAnnotationOptions {
  double tau = 0.05;
  IrregularThreshold mode = IrregularThreshold::Absolute;
};

bool irregular_pixel(bool background, double depth, double layout_depth, const IrregularAnnotationOptions& o = {});

// Row-major grids of equal size; throws pagc::Error(InvalidArgument) on a size mismatch.
std::vector<uint8_t> irregular_annotation(const std::vector<uint8_t>& background, const std::vector<double>& depth,
                                          const std::vector<double>& layout_depth,
                                          const IrregularAnnotationOptions& options = {});

}  // namespace pagc::geometry
