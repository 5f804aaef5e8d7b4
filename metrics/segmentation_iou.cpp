#include "metrics/segmentation_iou.h"

#include <cmath>
#include <limits>
#include <vector>

namespace pagc::metrics {
namespace {

double iou_of(const std::array<size_t, 3>& c) {
  const size_t d = c[0] + c[1] + c[2];
  return d ? static_cast<double>(c[0]) / static_cast<double>(d)
           : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void BinaryIoUAccumulator::add(const uint8_t* pred, const uint8_t* gt, size_t n) {
  std::array<size_t, 3> c[2]{};
  for (size_t i = 0; i < n; ++i) {
    if (gt[i] == ignore_) continue;
    const int g = gt[i] ? 1 : 0, p = pred[i] ? 1 : 0;
    if (p == g) {
      ++c[g][0];
    } else {
      ++c[p][1];  // false positive for the predicted class
      ++c[g][2];  // false negative for the true class
    }
  }
  add_counts(c[0], c[1]);
}

template <class T>
void BinaryIoUAccumulator::add_logits(const T* logits, const uint8_t* gt, size_t n) {
  std::vector<uint8_t> pred(n);
  for (size_t i = 0; i < n; ++i) pred[i] = logits[i] > T(0) ? 1 : 0;
  add(pred.data(), gt, n);
}

void BinaryIoUAccumulator::add_counts(const std::array<size_t, 3>& c0,
                                      const std::array<size_t, 3>& c1) {
  for (int k = 0; k < 3; ++k) {
    c_[0][k] += c0[k];
    c_[1][k] += c1[k];
  }
  ++images_;
  double s = 0.0;
  int m = 0;
  for (const auto* c : {&c0, &c1}) {
    const double v = iou_of(*c);
    if (std::isfinite(v)) { s += v; ++m; }
  }
  if (m) {
    per_image_sum_ += s / m;
    ++per_image_n_;
  }
}

double BinaryIoUAccumulator::iou(int cls) const { return iou_of(c_[cls ? 1 : 0]); }

double BinaryIoUAccumulator::miou() const { return 0.5 * (iou(0) + iou(1)); }

double BinaryIoUAccumulator::miou_per_image() const {
  return per_image_n_ ? per_image_sum_ / static_cast<double>(per_image_n_)
                      : std::numeric_limits<double>::quiet_NaN();
}

template void BinaryIoUAccumulator::add_logits<float>(const float*, const uint8_t*, size_t);
template void BinaryIoUAccumulator::add_logits<double>(const double*, const uint8_t*, size_t);

}  // namespace pagc::metrics
