#pragma once
// The network's input tensor from a decoded panorama: the model's config says how it was
// trained to see pixels (PanoFormer's loader uses the ImageNet statistics).
#include <vector>

#include "network/model_config.h"
#include "panorama/image_input.h"

namespace pagc {

// HWC float: RGB/255, then (x − mean)/std with the ImageNet statistics when norm is ImageNet.
std::vector<float> normalise_rgb(const RgbImage& img, InputNorm norm);

}  // namespace pagc
