#pragma once
// The layout decoded on the upright panorama, mapped into the photo's own pixels (R: photo →
// upright, gravity_rotation.h): each upright boundary point (column x, row y(φ)) is the ray
// d = ray(θ(x), φ), seen in the photo along Rᵀ·d. In the photo the boundaries are no longer one
// row per column and a corner's ceiling and floor points no longer share a column, so the result
// is polylines (cut where they cross the seam) and point pairs, in the photo's grid (its index
// coordinates, pixel i's centre at i).
#include <Eigen/Core>
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "panorama/align/gravity_rotation.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/image_input.h"
#include "panorama/output/layout_columns.h"

namespace pagc::align {

using Polyline = std::vector<Eigen::Vector2d>;

struct PhotoCorner {
  Eigen::Vector2d ceiling, floor;  // photo pixels
  Polyline edge;                   // the wall–wall edge from ceiling to floor (a curve in the photo)
};

struct PhotoLayout {
  int width = 0, height = 0;                  // the photo grid the points refer to
  std::vector<Eigen::Vector2d> ceiling_points, floor_points;  // one per upright column (NaN if φ is not finite)
  std::vector<Polyline> ceiling, floor;       // the same as polylines, cut at the seam and at NaN
  std::vector<PhotoCorner> corners;           // of the decoded layout, HorizonNet order
};

// corners: optional (nullptr: boundaries only), on its own grid.
PhotoLayout map_layout_to_photo(const output::LayoutColumns& upright, const geometry::CornerLayout* corners,
                                const Eigen::Matrix3d& r_photo_to_upright, int photo_width, int photo_height);

// layout.json's "photo_frame" group: "width", "height", "rotation_photo_to_upright" (3 rows),
// "uv" (corner k's ceiling then floor point as [x/W, y/H], like HorizonNet's but no longer
// sharing x), "corners_px" ([x_ceil, y_ceil, x_floor, y_floor] rows), "ceil_boundary_px",
// "floor_boundary_px" ([x, y] per upright column, null where undefined).
nlohmann::ordered_json photo_layout_json(const PhotoLayout& layout, const Alignment& alignment);

// The photo with the mapped layout drawn on it: the same colours and line rules as
// output/layout_overlay.h (cyan ceiling, yellow floor, red corner edges; 8-connected, no
// anti-aliasing, thickness max(1, round(H/256))).
RgbImage draw_photo_layout_overlay(const RgbImage& photo, const PhotoLayout& layout);

}  // namespace pagc::align
