#include "panorama/resample/edge_aware_upsample.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::resample {
namespace {

// The two source indices and bilinear weights along one axis for every output coordinate.
struct AxisTaps {
  std::vector<int> index;     // n × 2
  std::vector<float> weight;  // n × 2
};

AxisTaps axis_taps(const std::vector<double>& src, int src_size, bool periodic) {
  AxisTaps t;
  t.index.resize(src.size() * 2);
  t.weight.resize(src.size() * 2);
  for (size_t i = 0; i < src.size(); ++i) {
    // Rows: clamp the position first, so a row beyond the border acts as the border row.
    const double s = periodic ? src[i] : std::clamp(src[i], 0.0, double(src_size - 1));
    const int f = static_cast<int>(std::floor(s));
    const float a = static_cast<float>(s - f);
    t.index[i * 2] = periodic ? geometry::wrap_column(f, src_size) : std::min(f, src_size - 1);
    t.index[i * 2 + 1] = periodic ? geometry::wrap_column(f + 1, src_size) : std::min(f + 1, src_size - 1);
    t.weight[i * 2] = 1.0f - a;
    t.weight[i * 2 + 1] = a;
  }
  return t;
}

// exp(−t) for t ≥ 0 from a table with linear interpolation (relative error below 2e-6 at step
// 1/256), 0 beyond t_max: std::exp was most of the inner loop's time.
class NegExpTable {
 public:
  explicit NegExpTable(double t_max) : values_(static_cast<size_t>(t_max * 256.0) + 2) {
    for (size_t i = 0; i < values_.size(); ++i) values_[i] = static_cast<float>(std::exp(-double(i) / 256.0));
  }
  float operator()(float t) const {
    const float u = t * 256.0f;
    if (!(u < float(values_.size() - 1))) return 0.0f;
    const int i = static_cast<int>(u);
    const float f = u - float(i);
    return values_[i] + f * (values_[i + 1] - values_[i]);
  }

 private:
  std::vector<float> values_;
};

void check_image(const RgbImage& im, int w, int h, const char* what) {
  if (im.width != w || im.height != h || im.rgb.size() != size_t(w) * h * 3)
    throw Error(ErrorKind::InvalidArgument, std::string("upsample_depth_edge_aware: ") + what + " is " +
                                                std::to_string(im.width) + "x" + std::to_string(im.height) +
                                                ", expected " + std::to_string(w) + "x" + std::to_string(h) + " RGB");
}

}  // namespace

RgbImage resize_area_rgb(const RgbImage& image, int width, int height) {
  if (image.width == width && image.height == height) return image;
  cv::Mat src(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  RgbImage out;
  out.width = width;
  out.height = height;
  out.rgb.assign(dst.data, dst.data + dst.total() * 3);
  return out;
}

std::vector<float> upsample_depth_edge_aware(const std::vector<float>& depth, const SampleGrid& g,
                                             const RgbImage& guide, const RgbImage& guide_at_source,
                                             const EdgeAwareOptions& o) {
  const int sw = g.src_width, sh = g.src_height;
  if (sw <= 0 || sh <= 0 || depth.size() != size_t(sw) * sh || g.src_x.size() != size_t(g.width) ||
      g.src_y.size() != size_t(g.height))
    throw Error(ErrorKind::InvalidArgument, "upsample_depth_edge_aware: " + std::to_string(depth.size()) +
                                                " depths for a " + std::to_string(sw) + "x" + std::to_string(sh) +
                                                " source grid");
  if (!(o.sigma_colour > 0) || !(o.sigma_depth > 0))
    throw Error(ErrorKind::InvalidArgument, "upsample_depth_edge_aware: sigma_colour and sigma_depth must be > 0");
  check_image(guide, g.width, g.height, "the guide");
  check_image(guide_at_source, sw, sh, "the source-size guide");

  const AxisTaps tx = axis_taps(g.src_x, sw, true);
  const AxisTaps ty = axis_taps(g.src_y, sh, false);
  // ln D once per source pixel; NaN marks a depth that takes no part.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> log_depth(depth.size());
  for (size_t i = 0; i < depth.size(); ++i)
    log_depth[i] = (std::isfinite(depth[i]) && depth[i] > 0) ? std::log(depth[i]) : nan;
  const float kc = static_cast<float>(1.0 / (2.0 * o.sigma_colour * o.sigma_colour));
  const float kd = static_cast<float>(1.0 / (2.0 * o.sigma_depth * o.sigma_depth));
  // Beyond t = 60 (e^−60 ≈ 1e-26) a weight is 0; the colour weight's floor below keeps the side choice.
  const NegExpTable neg_exp(60.0);

  std::vector<float> out(size_t(g.width) * g.height);
  cv::parallel_for_(cv::Range(0, g.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const int* iy = &ty.index[size_t(y) * 2];
      const float* wy = &ty.weight[size_t(y) * 2];
      for (int x = 0; x < g.width; ++x) {
        const int* ix = &tx.index[size_t(x) * 2];
        const float* wx = &tx.weight[size_t(x) * 2];
        const uint8_t* c = &guide.rgb[(size_t(y) * g.width + x) * 3];
        int q[4];
        float b[4];
        int best = -1;
        float best_w = -1.0f;
        for (int n = 0; n < 4; ++n) {
          q[n] = iy[n >> 1] * sw + ix[n & 1];
          b[n] = std::isnan(log_depth[q[n]]) ? 0.0f : wy[n >> 1] * wx[n & 1];
          if (b[n] <= 0.0f) continue;  // invalid, or exactly a source pixel away
          const uint8_t* cq = &guide_at_source.rgb[size_t(q[n]) * 3];
          const float dr = float(c[0]) - cq[0], dg = float(c[1]) - cq[1], db = float(c[2]) - cq[2];
          // Floored so that a pixel unlike all 4 still picks the bilinear-nearest one.
          const float w = b[n] * std::max(neg_exp((dr * dr + dg * dg + db * db) * kc), 1e-30f);
          if (w > best_w) {
            best_w = w;
            best = n;
          }
        }
        float value = 0.0f;
        if (best < 0) {
          // No valid tap: plain bilinear of what is there (NaN stays NaN; a non-positive depth the
          // model gave stays as it was, which the writers treat as invalid).
          for (int n = 0; n < 4; ++n) value += wy[n >> 1] * wx[n & 1] * depth[q[n]];
        } else {
          const float ref = log_depth[q[best]];
          float sum_w = 0.0f, sum_wd = 0.0f;
          for (int n = 0; n < 4; ++n) {
            if (b[n] <= 0.0f) continue;
            const float dl = log_depth[q[n]] - ref;
            const float w = b[n] * neg_exp(dl * dl * kd);
            sum_w += w;
            sum_wd += w * depth[q[n]];
          }
          value = sum_wd / sum_w;  // sum_w ≥ b[best] > 0
        }
        out[size_t(y) * g.width + x] = value;
      }
    }
  });
  return out;
}

}  // namespace pagc::resample
