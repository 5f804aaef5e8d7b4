#pragma once
// PNG encoding through OpenCV (imencode) and an atomic write (atomic_file.h). OpenCV's channel
// order is BGR; the writers keep RGB in memory and convert here only.
#include <string>

#include <opencv2/core.hpp>

#include "panorama/image_input.h"

namespace pagc::output {

// mat: CV_8UC1, CV_16UC1 or CV_8UC3 (BGR). Throws Error(BadFile) naming the path when encoding
// or writing fails.
void write_png(const std::string& path, const cv::Mat& mat);

// HWC RGB → an owning CV_8UC3 BGR matrix; checks the buffer size.
cv::Mat bgr_mat_from_rgb(const RgbImage& image, const std::string& what, const std::string& path);
// CV_8UC3 BGR → RgbImage.
RgbImage rgb_from_bgr_mat(const cv::Mat& bgr);

}  // namespace pagc::output
