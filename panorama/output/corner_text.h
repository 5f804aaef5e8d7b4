#pragma once
// HorizonNet `label_cor` text of a corner layout (docs/spec/GEOMETRY.md §2.2): 2N lines "x y", corner k's
// ceiling point then its floor point, in the layout's order, index coordinates (pixel i's centre
// at i) of the layout's W×H grid. Read back by geometry::parse_cor_txt / read_cor_txt.
#include <string>

#include "panorama/geometry/layout_corners.h"

namespace pagc::output {

// Fixed-point with `decimals` digits (default 6: 10⁻⁶ px, far below what any layout test needs).
std::string format_cor_txt(const geometry::CornerLayout& layout, int decimals = 6);
// Atomic (atomic_file.h). Throws Error(InvalidArgument) on fewer than 3 corners or a value that
// is not finite.
void write_cor_txt(const std::string& path, const geometry::CornerLayout& layout, int decimals = 6);

}  // namespace pagc::output
