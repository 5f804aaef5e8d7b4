#include "pipeline/image_input.h"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/error.h"

namespace pagc {
namespace {

// Reads width and height from a PNG or JPEG header without decoding (to refuse huge images
// before OpenCV allocates them). Returns false when the format is not recognised.
bool peek_size(const std::vector<uint8_t>& b, int64_t* w, int64_t* h) {
  if (b.size() >= 24 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') {
    *w = (int64_t(b[16]) << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
    *h = (int64_t(b[20]) << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
    return true;
  }
  if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
    size_t i = 2;
    while (i + 9 < b.size()) {
      if (b[i] != 0xFF) return false;
      const uint8_t marker = b[i + 1];
      const size_t len = (size_t(b[i + 2]) << 8) | b[i + 3];
      if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
        *h = (int64_t(b[i + 5]) << 8) | b[i + 6];
        *w = (int64_t(b[i + 7]) << 8) | b[i + 8];
        return true;
      }
      i += 2 + len;
    }
  }
  return false;
}

}  // namespace

RgbImage decode_panorama(const std::vector<uint8_t>& bytes, const std::string& name,
                         const ImageLoadOptions& options) {
  if (bytes.empty()) throw Error(ErrorKind::BadFile, "image '" + name + "' is empty (0 bytes)");
  int64_t pw = 0, ph = 0;
  if (peek_size(bytes, &pw, &ph) && pw * ph > options.max_pixels)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(pw) + "x" + std::to_string(ph) +
                                        ", larger than the " + std::to_string(options.max_pixels) +
                                        "-pixel limit; downscale it first");
  cv::Mat raw;
  try {
    raw = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::BadFile, "image '" + name + "' could not be decoded: " + e.what());
  }
  if (raw.empty())
    throw Error(ErrorKind::BadFile, "image '" + name + "' is not a readable JPEG or PNG (corrupt or another format)");
  if (raw.cols < 8 || raw.rows < 4)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(raw.cols) + "x" +
                                        std::to_string(raw.rows) + ", too small for a panorama");
  if (!options.force_resize && raw.cols != 2 * raw.rows)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(raw.cols) + "x" +
                                        std::to_string(raw.rows) +
                                        ", not a 2:1 equirectangular panorama (use --force-resize to stretch it)");
  cv::Mat m8;
  if (raw.depth() == CV_16U)
    raw.convertTo(m8, CV_8U, 1.0 / 257.0);
  else if (raw.depth() == CV_8U)
    m8 = raw;
  else
    raw.convertTo(m8, CV_8U);
  cv::Mat rgb;
  switch (m8.channels()) {
    case 1: cv::cvtColor(m8, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(m8, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(m8, rgb, cv::COLOR_BGRA2RGB); break;
    default:
      throw Error(ErrorKind::BadFile, "image '" + name + "' has " + std::to_string(m8.channels()) +
                                          " channels; expected 1, 3 or 4");
  }
  RgbImage out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

RgbImage load_panorama(const std::string& path, const ImageLoadOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorKind::BadFile, "cannot open image '" + path + "'");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return decode_panorama(bytes, path, options);
}

RgbImage resize_rgb(const RgbImage& img, int width, int height) {
  if (img.width == width && img.height == height) return img;
  cv::Mat src(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  RgbImage out;
  out.width = width;
  out.height = height;
  out.rgb.assign(dst.data, dst.data + dst.total() * 3);
  return out;
}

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
