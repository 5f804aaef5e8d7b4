#pragma once
// Rotating an equirectangular panorama (or a per-pixel map on its grid) by a 3×3 rotation, by
// inverse mapping: destination pixel (x, y) has the ray d (docs/spec/GEOMETRY.md §1.1/§1.2) and shows the
// source at Rᵀ·d, where R maps source directions to destination directions (d_dst = R·d_src).
// Columns wrap around the seam; rows clamp at the poles. Destination and source share the grid
// size. A round trip (rotate, then rotate by Rᵀ) loses only what two bilinear resamplings lose.
#include <Eigen/Core>
#include <vector>

#include "panorama/image_input.h"

namespace pagc::align {

enum class MapSampling {
  Bilinear,   // probabilities, weights
  Nearest,    // masks (0/1), labels
  DepthAware, // depth: bilinear where the 4 neighbours agree (max/min ≤ 1 + jump), else nearest;
              // a non-finite or ≤ 0 neighbour (invalid) also falls back to nearest
};

// Continuous source pixel (index coordinates) that destination pixel (x, y) samples.
Eigen::Vector2d source_pixel(const Eigen::Matrix3d& r_src_to_dst, double x, double y, int width, int height);
// Where a source pixel lands in the destination (the inverse of source_pixel).
Eigen::Vector2d map_pixel(const Eigen::Matrix3d& r_src_to_dst, double x, double y, int width, int height);

// Bilinear RGB. Identity R returns the image unchanged (bit-exact).
RgbImage rotate_panorama(const RgbImage& image, const Eigen::Matrix3d& r_src_to_dst);
// One float per pixel, H×W row-major. depth_jump: the relative jump above which DepthAware stops
// blending (0.05: neighbours more than 5 % apart are not averaged).
std::vector<float> rotate_map(const std::vector<float>& values, int width, int height,
                              const Eigen::Matrix3d& r_src_to_dst, MapSampling sampling,
                              double depth_jump = 0.05);

// 3-D points (metres, any frame of §1.2) by R: p' = R·p, in place, xyz interleaved.
void rotate_points(std::vector<float>& xyz, const Eigen::Matrix3d& r);

}  // namespace pagc::align
