#include "synth/camera_pipeline.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "synth/lens_stitching.h"
#include "synth/panorama_blur.h"
#include "synth/sensor_noise.h"
#include "synth/tone_curve.h"
#include "synth/tripod_patch.h"

namespace pagc::synth {

FloatRgbImage camera_input_linear(const RenderedPanorama& image) {
  if (image.linear.size() == image.rgb.rgb.size() && !image.linear.empty()) {
    FloatRgbImage out(image.rgb.width, image.rgb.height);
    out.rgb = image.linear;
    return out;
  }
  float table[256];
  for (int v = 0; v < 256; ++v) table[v] = static_cast<float>(std::pow(v / 255.0, 2.2));
  FloatRgbImage out(image.rgb.width, image.rgb.height);
  for (size_t i = 0; i < image.rgb.rgb.size(); ++i) out.rgb[i] = table[image.rgb.rgb[i]];
  return out;
}

double metered_luminance(const FloatRgbImage& linear) {
  const int w = linear.width, h = linear.height;
  double log_sum = 0.0, weight = 0.0;
  for (int y = 0; y < h; ++y) {
    const double cos_phi = std::cos(geometry::latitude(y, h));  // a row's share of the sphere
    const float* p = linear.row(y);
    double row = 0.0;
    for (int x = 0; x < w; ++x) {
      const double lum = 0.2126 * p[3 * x] + 0.7152 * p[3 * x + 1] + 0.0722 * p[3 * x + 2];
      row += std::log(std::max(lum, 0.0) + 1e-4);  // the offset keeps black pixels finite
    }
    log_sum += cos_phi * row;
    weight += cos_phi * w;
  }
  return std::exp(log_sum / weight);
}

RgbImage jpeg_roundtrip(RgbImage rgb, int quality) {
  // OpenCV codes BGR: swap R and B in place, wrap without a copy, code, swap back on the way out.
  auto swap_rb = [](uint8_t* p, size_t pixels) {
    for (size_t i = 0; i < pixels; ++i) std::swap(p[3 * i], p[3 * i + 2]);
  };
  const size_t pixels = static_cast<size_t>(rgb.width) * rgb.height;
  swap_rb(rgb.rgb.data(), pixels);
  const cv::Mat bgr(rgb.height, rgb.width, CV_8UC3, rgb.rgb.data());
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw Error(ErrorKind::Internal, "synthetic camera: JPEG encoding at quality " + std::to_string(quality) + " failed");
  cv::Mat back(rgb.height, rgb.width, CV_8UC3, rgb.rgb.data());  // decoded into rgb's own buffer
  cv::imdecode(bytes, cv::IMREAD_COLOR, &back);
  if (back.cols != rgb.width || back.rows != rgb.height || back.type() != CV_8UC3 || !back.isContinuous())
    throw Error(ErrorKind::Internal, "synthetic camera: JPEG decoding failed");
  if (back.data != rgb.rgb.data()) std::copy(back.data, back.data + 3 * pixels, rgb.rgb.begin());  // OpenCV reallocated
  swap_rb(rgb.rgb.data(), pixels);
  return rgb;
}

CameraOutput apply_camera(FloatRgbImage img, const CameraModel& m) {
  CameraOutput out;
  CameraApplied& a = out.applied;
  a.metered_luminance = metered_luminance(img);
  a.exposure_gain = std::clamp(m.exposure_target * std::exp2(m.exposure_bias_ev) / a.metered_luminance, 1.0 / 16, 16.0);
  const std::array<double, 3> gain = {a.exposure_gain * m.wb_gain[0], a.exposure_gain * m.wb_gain[1],
                                      a.exposure_gain * m.wb_gain[2]};
  stitch_lenses(img, m, gain, &a);
  blur_panorama(img, m.blur_sigma_deg, &a.blur_sigma_px);
  add_sensor_noise(img, m.noise_shot, m.noise_read, m.noise_chroma, m.seed);
  const ToneCurveTable tone(m.white_point, m.contrast);
  for (float& v : img.rgb) v = tone(v);
  a.tripod_first_row = apply_tripod_patch(img, m);
  RgbImage rgb;
  rgb.width = img.width;
  rgb.height = img.height;
  rgb.rgb.resize(img.rgb.size());
  for (size_t i = 0; i < img.rgb.size(); ++i)
    rgb.rgb[i] = static_cast<uint8_t>(std::clamp(255.0f * img.rgb[i] + 0.5f, 0.0f, 255.0f));
  out.rgb = jpeg_roundtrip(std::move(rgb), m.jpeg_quality);
  return out;
}

}  // namespace pagc::synth
