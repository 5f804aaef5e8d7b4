#pragma once
// The list file of `pagc eval` and the ground truth it names.
//
// One entry per line: `image depth [depth_scale] [layout] [camera_height=<m>] [layout_prediction=<file>]`
// separated by spaces or tabs (the PanoFormer/UniFuse split style, extended); blank lines and lines
// starting with '#' are skipped. After the two paths the order is free: a plain number is the depth
// scale (units per metre), `camera_height=` the GT camera height in metres, `layout_prediction=` a
// layout (same formats as the GT) scored instead of the network's decoded one (a baseline, or
// another method's output), anything else the GT layout file. Relative paths are relative to the
// root (by default the list file's folder). A depth of `-` means the entry has no GT depth.
//   depth   16-bit (or 8-bit) one-channel PNG, metres = value / depth_scale (0 = invalid); default
//           scale 1000 (Structured3D mm; Stanford2D3D uses 512, Matterport3D 4000); or a float32
//           .npy, metres = value / depth_scale with a default scale of 1. Non-finite or ≤ 0 is
//           invalid. A depth map of another size is resized to the network's grid with OpenCV's
//           INTER_NEAREST (what PanoFormer's loaders do).
//   layout  HorizonNet corner text (.txt, `x y` per point in the pixels of the line's image),
//           HorizonNet/pagc layout JSON with "uv", MatterportLayout JSON (PanoAnnotator), or a
//           ZInD pano `zind_data.json#pano_15` (its layout_visible) / `zind_data.json#pano_15/layout_raw`.
#include <optional>
#include <string>
#include <vector>

#include "panorama/geometry/layout_corners.h"

namespace pagc::cli {

struct EvalEntry {
  int line = 0;
  std::string image, depth, layout;  // depth empty: no GT depth
  std::string layout_prediction;     // empty: score the network's decoded layout
  std::optional<double> depth_scale;
  std::optional<double> camera_height;
};

// Throws CliError(kBadInput) "<list>:<line>: ..." on a malformed line or an empty list.
std::vector<EvalEntry> read_eval_list(const std::string& list_path, const std::string& root);

// GT depth in metres on the width×height grid, NaN where invalid (everywhere when the entry has
// none). Throws Error(BadFile).
std::vector<float> read_gt_depth(const EvalEntry& e, double default_png_scale, int width, int height);

// The GT layout on the width×height grid; image_width/height: the line's image as read.
// Throws Error(BadFile).
geometry::CornerLayout read_gt_layout(const std::string& path, int image_width, int image_height, int width,
                                      int height);

// Corners from a w0×h0 grid to w1×h1, angle-preserving (pixel centres at integers).
geometry::CornerLayout rescale_corners(const geometry::CornerLayout& l, int width, int height);

}  // namespace pagc::cli
