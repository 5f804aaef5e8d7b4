#pragma once
// Reading a panorama for the network: any JPEG/PNG OpenCV decodes (8- or 16-bit, grey, RGB,
// RGBA), checked to be 2:1 equirectangular (unless forced), resized with bicubic interpolation
// (as PanoFormer's data loader does) and normalised. Refuses images too large to decode within
// bounded memory.
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/model_config.h"

namespace pagc {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // HWC, 8-bit RGB
};

struct ImageLoadOptions {
  bool force_resize = false;            // accept a non-2:1 image (stretched)
  int64_t max_pixels = 16384LL * 8192;  // larger images are refused before decoding
};

// Throws Error(BadFile) naming the file: unreadable, not an image, corrupt, empty, too small,
// too large, or not 2:1.
RgbImage load_panorama(const std::string& path, const ImageLoadOptions& options = {});
RgbImage decode_panorama(const std::vector<uint8_t>& bytes, const std::string& name,
                         const ImageLoadOptions& options = {});

// Bicubic resize to width×height (OpenCV INTER_CUBIC), 8-bit RGB.
RgbImage resize_rgb(const RgbImage& img, int width, int height);

// HWC float: RGB/255, then (x − mean)/std with the ImageNet statistics when norm is ImageNet.
std::vector<float> normalise_rgb(const RgbImage& img, InputNorm norm);

}  // namespace pagc
