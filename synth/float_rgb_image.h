#pragma once
// A float RGB panorama, H×W×3, row-major, channels interleaved. The camera pipeline
// (camera_pipeline.h) takes one in linear light (1.0: the brightest a diffuse white surface gets
// under the renderer's light; brighter, lamps and windows, is allowed) and works on display
// values in [0, 1] after its tone curve.
#include <cstddef>
#include <vector>

namespace pagc::synth {

struct FloatRgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;

  FloatRgbImage() = default;
  FloatRgbImage(int w, int h) : width(w), height(h), rgb(3 * static_cast<size_t>(w) * h, 0.0f) {}
  float* row(int y) { return rgb.data() + 3 * static_cast<size_t>(y) * width; }
  const float* row(int y) const { return rgb.data() + 3 * static_cast<size_t>(y) * width; }
};

}  // namespace pagc::synth
