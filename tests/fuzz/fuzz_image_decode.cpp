// libFuzzer target: the panorama decoder (panorama/image_input.h, decode_panorama) on any bytes.
// It either returns an 8-bit RGB image within the pixel limit or throws pagc::Error; a decoded
// image then resizes and normalises. max_pixels is small so no input can make it allocate more
// than a few MiB (the limit is checked from the PNG/JPEG header before decoding). Any other
// exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <vector>

#include "base/error.h"
#include "api/model_input.h"
#include "panorama/image_input.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::setNumThreads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pagc::ImageLoadOptions o;
  o.max_pixels = 256 * 128;
  o.force_resize = (size & 1) != 0;  // non-2:1 images reach the conversions too
  try {
    const pagc::RgbImage img = decode_panorama(std::vector<std::uint8_t>(data, data + size), "fuzz", o);
    if (img.width < 1 || img.height < 1 || int64_t(img.width) * img.height > o.max_pixels ||
        img.rgb.size() != size_t(img.width) * img.height * 3)
      __builtin_trap();
    const pagc::RgbImage small = pagc::resize_rgb(img, 16, 8);
    if (small.rgb.size() != 16u * 8 * 3) __builtin_trap();
    const auto v = pagc::normalise_rgb(small, pagc::InputNorm::ImageNet);
    if (v.size() != small.rgb.size()) __builtin_trap();
  } catch (const pagc::Error&) {
  }
  return 0;
}
