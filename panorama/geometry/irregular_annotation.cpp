#include "panorama/geometry/irregular_annotation.h"

#include <cmath>
#include <string>

#include "base/error.h"

namespace pagc::geometry {

bool irregular_pixel(bool background, double depth, double layout_depth, const IrregularAnnotationOptions& o) {
  if (!background || !std::isfinite(depth) || !(depth > 0.0)) return false;
  if (!std::isfinite(layout_depth)) return true;
  const double diff = std::abs(layout_depth - depth);
  return o.mode == IrregularThreshold::Absolute ? diff > o.tau : diff / depth > o.tau;
}

std::vector<uint8_t> irregular_annotation(const std::vector<uint8_t>& background, const std::vector<double>& depth,
                                          const std::vector<double>& layout_depth,
                                          const IrregularAnnotationOptions& options) {
  if (background.size() != depth.size() || layout_depth.size() != depth.size())
    throw Error(ErrorKind::InvalidArgument, "irregular_annotation: background (" + std::to_string(background.size()) +
                                                "), depth (" + std::to_string(depth.size()) + ") and layout depth (" +
                                                std::to_string(layout_depth.size()) + ") must have one size");
  std::vector<uint8_t> ir(depth.size());
  for (size_t i = 0; i < depth.size(); ++i)
    ir[i] = irregular_pixel(background[i] != 0, depth[i], layout_depth[i], options) ? 1 : 0;
  return ir;
}

}  // namespace pagc::geometry
