#include "api/model_input.h"

namespace pagc {

std::vector<float> normalise_rgb(const RgbImage& img, InputNorm norm) {
  static const float mean[3] = {0.485f, 0.456f, 0.406f}, stdv[3] = {0.229f, 0.224f, 0.225f};
  std::vector<float> out(img.rgb.size());
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    const float x = static_cast<float>(img.rgb[i]) / 255.0f;
    out[i] = norm == InputNorm::ImageNet ? (x - mean[i % 3]) / stdv[i % 3] : x;
  }
  return out;
}

}  // namespace pagc
