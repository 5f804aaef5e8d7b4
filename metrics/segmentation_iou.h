#pragma once
// Binary segmentation mIoU (docs/spec/GEOMETRY.md §6.3): background vs not, irregular vs regular.
// Default: TP/FP/FN of both classes accumulated over the whole set (ignore-label pixels left
// out), IoU_c = TP_c/(TP_c + FP_c + FN_c), mIoU = ½(IoU_0 + IoU_1). Option: the mean of per-image
// mIoUs, where a class absent from both prediction and GT of an image is left out of that image.
// Logits are binarised at σ > 0.5, i.e. z > 0.
#include <array>
#include <cstddef>
#include <cstdint>

namespace pagc::metrics {

class BinaryIoUAccumulator {
 public:
  explicit BinaryIoUAccumulator(uint8_t ignore_label = 255) : ignore_(ignore_label) {}

  // gt: 0/1 or the ignore label; pred: 0/1.
  void add(const uint8_t* pred, const uint8_t* gt, size_t n);
  template <class T>
  void add_logits(const T* logits, const uint8_t* gt, size_t n);

  double iou(int cls) const;      // over the set; NaN when the class never occurs
  double miou() const;            // ½(IoU_0 + IoU_1) over the set
  double miou_per_image() const;  // mean of per-image mIoUs
  size_t images() const { return images_; }

 private:
  void add_counts(const std::array<size_t, 3>& c0, const std::array<size_t, 3>& c1);
  uint8_t ignore_;
  std::array<size_t, 3> c_[2]{};  // per class: TP, FP, FN
  double per_image_sum_ = 0.0;
  size_t images_ = 0, per_image_n_ = 0;
};

}  // namespace pagc::metrics
