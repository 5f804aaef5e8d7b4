#include "panorama/output/png_file.h"

#include <cstring>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "base/atomic_file.h"
#include "panorama/output/grid_check.h"

namespace pagc::output {

void write_png(const std::string& path, const cv::Mat& mat) {
  const int t = mat.type();
  if (mat.empty() || (t != CV_8UC1 && t != CV_16UC1 && t != CV_8UC3))
    throw Error(ErrorKind::Internal, "cannot write PNG '" + path +
                                         "': expected a non-empty 8-bit grey, 16-bit grey or 8-bit BGR image");
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(".png", mat, bytes);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::BadFile, "cannot encode PNG '" + path + "': " + e.msg);
  }
  if (!ok) throw Error(ErrorKind::BadFile, "cannot encode PNG '" + path + "': OpenCV's encoder failed");
  write_file_atomic(path, bytes.data(), bytes.size());
}

cv::Mat bgr_mat_from_rgb(const RgbImage& image, const std::string& what, const std::string& path) {
  if (image.rgb.size() % 3 != 0)
    throw Error(ErrorKind::InvalidArgument, what + " '" + path + "': the RGB buffer has " +
                                                std::to_string(image.rgb.size()) +
                                                " bytes, not a multiple of 3");
  require_grid(what + " (image)", path, image.rgb.size() / 3, image.width, image.height);
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

RgbImage rgb_from_bgr_mat(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  RgbImage out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.resize(static_cast<size_t>(rgb.cols) * rgb.rows * 3);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(out.rgb.data() + static_cast<size_t>(y) * rgb.cols * 3, rgb.ptr<uint8_t>(y),
                static_cast<size_t>(rgb.cols) * 3);
  return out;
}

}  // namespace pagc::output
