#include "tools/pagc/view_image_embed.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/pagc/base64.h"

namespace pagc::cli {

std::string image_data_url(const std::string& path, int max_width, std::string* problem) {
  const auto fail = [&](const std::string& why) {
    if (problem) *problem = why;
    return std::string();
  };
  std::ifstream f(path, std::ios::binary);
  if (!f) return fail("'" + path + "' not found");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const bool png = bytes.size() > 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
  const bool jpeg = bytes.size() > 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (!png && !jpeg) return fail("'" + path + "' is not a PNG or JPEG");
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (img.empty()) return fail("'" + path + "' cannot be decoded");
  if (img.cols <= max_width)
    return std::string("data:image/") + (png ? "png" : "jpeg") + ";base64," + base64_encode(bytes.data(), bytes.size());
  cv::Mat small;
  const int h = std::max(1, int(double(img.rows) * max_width / img.cols + 0.5));
  cv::resize(img, small, cv::Size(max_width, h), 0, 0, cv::INTER_AREA);
  std::vector<unsigned char> jpg;
  if (!cv::imencode(".jpg", small, jpg, {cv::IMWRITE_JPEG_QUALITY, 90})) return fail("'" + path + "' cannot be re-encoded");
  return "data:image/jpeg;base64," + base64_encode(jpg.data(), jpg.size());
}

}  // namespace pagc::cli
