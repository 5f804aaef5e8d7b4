#pragma once
// Reading a panorama for the network: any JPEG/PNG OpenCV decodes (8- or 16-bit, grey, RGB,
// RGBA; alpha is dropped, 16-bit is scaled by 1/257), checked to be 2:1 equirectangular (unless
// forced), resized with bicubic interpolation (as PanoFormer's data loader does); the network's
// normalisation is api/model_input.h.
// The size is read from the PNG/JPEG header and checked against max_pixels before anything is
// decoded, so memory stays bounded (about 17 bytes per allowed pixel at worst: 16-bit RGBA decode
// plus the 8-bit copies); other formats (BMP, TIFF, WebP, ...), truncated JPEGs and headers
// without a size are refused.
#include <cstdint>
#include <string>
#include <vector>

namespace pagc {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // HWC, 8-bit RGB
};

struct ImageLoadOptions {
  bool force_resize = false;            // accept a non-2:1 image (stretched)
  int64_t max_pixels = 16384LL * 8192;  // larger images are refused before decoding
};

// Throws Error(BadFile) naming the file: unreadable or not a regular file, not a PNG/JPEG, corrupt
// or truncated, empty, too small (< 8x4), too large (more than max_pixels, or a file bigger than
// any image within that limit), or not 2:1.
RgbImage load_panorama(const std::string& path, const ImageLoadOptions& options = {});
RgbImage decode_panorama(const std::vector<uint8_t>& bytes, const std::string& name,
                         const ImageLoadOptions& options = {});

// Bicubic resize to width×height (OpenCV INTER_CUBIC), 8-bit RGB.
RgbImage resize_rgb(const RgbImage& img, int width, int height);

}  // namespace pagc
