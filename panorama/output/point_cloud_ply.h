#pragma once
// Coloured point cloud of an equirectangular depth map as a binary little-endian PLY.
//
// One vertex per sampled pixel (x, y) with finite D > 0 (and D ≤ max_depth_m when that is > 0,
// and not within the pole mask's angles of the zenith or nadir, pole_mask.h),
// pixels sampled where x % stride == 0 and y % stride == 0, in row-major order. Position, in
// metres, in the camera frame of docs/spec/GEOMETRY.md §1.2 (x right, y DOWN, z forward at θ = 0):
//   P = D · d(θ(x), φ(y)),  d = (cosφ sinθ, sinφ, cosφ cosθ),
//   θ(x) = 2π(x + ½)/W − π,  φ(y) = π(y + ½)/H − π/2   (§1.1, pixel centres, φ positive down)
// since D is the Euclidean range along the ray (§1.4), never z-depth. Computed in double
// (conventions.h tables), stored as float32. Colour: the image's RGB at the same pixel.
//
// Layout: "ply", "format binary_little_endian 1.0", comments, "element vertex N",
// properties float x, y, z and uchar red, green, blue, "end_header\n", then N × 15 bytes. The
// comments include the axis convention (axis_convention.h).
// Viewers that assume y up show the room upside down; the frame is kept as the spec defines it.
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/geometry/pole_mask.h"
#include "panorama/image_input.h"

namespace pagc::output {

struct PointCloudOptions {
  int stride = 1;            // ≥ 1
  double max_depth_m = 0.0;  // > 0: pixels farther than this are left out
  geometry::PoleMask mask;   // pixels near the zenith / nadir left out
};

// depth_m: image.height × image.width, metres. Throws Error(InvalidArgument) on size mismatches
// or a bad option. `vertices` (optional) receives N.
std::vector<uint8_t> encode_point_cloud_ply(const std::vector<float>& depth_m, const RgbImage& image,
                                            const PointCloudOptions& options = {},
                                            int64_t* vertices = nullptr);
// Atomic (atomic_file.h); returns the number of vertices written.
int64_t write_point_cloud_ply(const std::string& path, const std::vector<float>& depth_m,
                              const RgbImage& image, const PointCloudOptions& options = {});

}  // namespace pagc::output
