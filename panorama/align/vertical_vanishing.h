#pragma once
// The vertical vanishing direction (gravity) of an equirectangular panorama from its straight
// edges, the approach of HorizonNet's preprocessing (pano_lsd_align.py), written anew:
//   1. render `views` perspective views around the equator (heading 2πk/views, no pitch, square,
//      view_fov_deg wide, view_size pixels: about the panorama's own angular resolution);
//   2. detect line segments in each (OpenCV's LSD, cv::createLineSegmentDetector);
//   3. lift each segment to the unit normal n of its great circle in the photo frame (the plane
//      through the camera and both end rays); a segment of a vertical edge has n ⟂ gravity;
//   4. keep the near-vertical ones (great circle within max_tilt_deg of the image's own vertical),
//      RANSAC over pairs (v = n_i × n_j, inliers |n·v| < sin(inlier_deg), weighted by the
//      segment's angular length), then weighted least squares: v = the eigenvector of Σ w n nᵀ
//      with the smallest eigenvalue, re-selecting inliers around it a few times.
// Deterministic (a fixed RANSAC seed). Axes: docs/spec/GEOMETRY.md §1.2 (y down); the result points down.
#include <Eigen/Core>
#include <string>

#include "panorama/image_input.h"

namespace pagc::align {

struct VanishingOptions {
  int views = 12;
  double view_fov_deg = 90.0;
  int view_size = 0;             // 0: clamp(W/4, 96, 640) pixels
  double min_length_frac = 0.04; // segments shorter than this fraction of view_size are dropped
  double max_tilt_deg = 35.0;    // tilts beyond this are not searched for
  double inlier_deg = 1.0;       // great circle to vertical, for a segment to vote
  int min_segments = 8;          // fewer voting segments: no estimate
  int ransac_iterations = 400;
  // Rows [valid_row_begin, valid_row_end) of the panorama hold the photo (a partial panorama on
  // its padded canvas); a segment with an end outside them is dropped (padding is replicated edge
  // rows: vertical streaks that are no edges). 0, 0: every row.
  int valid_row_begin = 0, valid_row_end = 0;
};

struct VerticalEstimate {
  bool found = false;
  Eigen::Vector3d down{0, 1, 0};  // unit gravity direction in the photo frame (identity when !found)
  int segments = 0;               // segments that voted (inliers of the final fit)
  int candidates = 0;             // near-vertical segments considered
  int detected = 0;               // all segments LSD found (after the length cut)
  double residual_deg = 0.0;      // weighted RMS of asin|n·v| over the voters
  std::string note;               // why nothing was found
};

VerticalEstimate estimate_vertical(const RgbImage& panorama, const VanishingOptions& options = {});

}  // namespace pagc::align
