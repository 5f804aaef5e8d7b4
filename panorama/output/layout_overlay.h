#pragma once
// The layout drawn on the panorama (8-bit RGB PNG): the ceiling and floor boundaries as
// polylines through every column's boundary point, and each corner of a decoded layout as a
// vertical segment from its ceiling row to its floor row (the wall–wall edge).
//
// Column x of the layout (W_l columns) sits at θ(x) (docs/spec/GEOMETRY.md §1.1), drawn at the image's
// continuous column x(θ) for the image width and at row y(φ) = H_i(φ/π + ½) − ½ for the image
// height, rounded to the nearest pixel: an image of the layout's size gets boundary pixel
// (x, round(y(φ(x)))) exactly. The polylines do not join across the seam (column W−1 to 0); a
// column with a non-finite φ breaks its line. Corners are drawn first, boundaries on top; lines
// are 8-connected without anti-aliasing, so every drawn pixel has exactly the option's colour.
#include <array>
#include <cstdint>
#include <string>

#include "panorama/geometry/layout_corners.h"
#include "panorama/image_input.h"
#include "panorama/output/layout_columns.h"

namespace pagc::output {

struct LayoutOverlayOptions {
  std::array<uint8_t, 3> ceiling_rgb{0, 255, 255};  // cyan
  std::array<uint8_t, 3> floor_rgb{255, 255, 0};    // yellow
  std::array<uint8_t, 3> corner_rgb{255, 0, 0};     // red
  int thickness = 0;                                // pixels; 0: max(1, round(H_image/256))
};

// corners: optional (nullptr: boundaries only), in its own grid (corners->width/height).
RgbImage draw_layout_overlay(const RgbImage& image, const LayoutColumns& columns,
                             const geometry::CornerLayout* corners = nullptr,
                             const LayoutOverlayOptions& options = {});
// Atomic (atomic_file.h).
void write_layout_overlay_png(const std::string& path, const RgbImage& image, const LayoutColumns& columns,
                              const geometry::CornerLayout* corners = nullptr,
                              const LayoutOverlayOptions& options = {});

}  // namespace pagc::output
