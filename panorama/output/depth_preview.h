#pragma once
// Colourised depth preview (8-bit RGB PNG) for looking at a result, not for measuring it.
//
// Range [lo, hi] in metres: fixed [0, max_depth_m] when max_depth_m > 0, otherwise robust
// percentiles P_low..P_high (defaults 2 and 98; numpy-linear, height_ratio.h) of the valid depths.
// Valid means finite and > 0. A valid pixel maps to level ⌊255·clamp((D − lo)/(hi − lo), 0, 1) + ½⌋
// of the colormap (OpenCV's cv::applyColorMap tables), so near is level 0 (Turbo: dark blue,
// Inferno: black) and far is level 255 (Turbo: dark red, Inferno: pale yellow). When hi − lo is
// below 1 mm every valid pixel gets level 128. Invalid pixels get `invalid_rgb` (black).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/image_input.h"

namespace pagc::output {

enum class DepthColormap { Turbo, Inferno, Viridis };

struct DepthPreviewOptions {
  DepthColormap colormap = DepthColormap::Turbo;
  double max_depth_m = 0.0;  // > 0: fixed range [0, max_depth_m]; 0: percentiles
  double low_percentile = 2.0, high_percentile = 98.0;
  std::array<uint8_t, 3> invalid_rgb{0, 0, 0};
};

struct DepthPreviewRange {
  double lo_m = 0.0, hi_m = 0.0;  // the range that was mapped to levels 0..255
  int64_t valid_pixels = 0;
};

// The level (0..255) a depth maps to, or −1 when invalid.
int depth_preview_level(float depth_m, const DepthPreviewRange& range);
DepthPreviewRange depth_preview_range(const std::vector<float>& depth_m, int width, int height,
                                      const DepthPreviewOptions& options = {});
// The colour of a level in `colormap`, RGB.
std::array<uint8_t, 3> colormap_rgb(DepthColormap colormap, int level);

RgbImage colourise_depth(const std::vector<float>& depth_m, int width, int height,
                         const DepthPreviewOptions& options = {}, DepthPreviewRange* used = nullptr);
// Atomic (atomic_file.h); returns the range used (for the log or the summary).
DepthPreviewRange write_depth_preview_png(const std::string& path, const std::vector<float>& depth_m,
                                          int width, int height, const DepthPreviewOptions& options = {});

}  // namespace pagc::output
