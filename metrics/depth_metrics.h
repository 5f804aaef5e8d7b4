#pragma once
// Depth metrics of docs/spec/GEOMETRY.md §6.1.
//
// Standard (the project's canonical metrics, §6.1.1), per image on M = mask ∧ finite(gt) ∧
// gt > min_depth ∧ gt ≤ max_depth, with p = pred[M], g = gt[M]:
//   MAE = mean|p−g|, AbsRel (= "MRE") = mean|p−g|/g, SqRel = mean (p−g)²/g,
//   RMSE = √mean (p−g)², RMSElog = √mean (log10 p − log10 g)², log10 = mean|log10 p − log10 g|,
//   δ_t = mean[max(p/g, g/p) < 1.25^t] (strict).
// No clamp of the prediction unless asked for (UniFuse clamps both to [0.1, 10]); a
// non-positive prediction makes the log metrics NaN, honestly.
//
// PanoFormer-compat (§6.1.3, what the PAGCNet authors' code computes): both maps multiplied by the
// mask (masked pixels become exactly 0), clamped to [0.1, 16], every metric averaged over ALL
// pixels of the batch, RMSE square-rooted per batch, batches averaged weighted by their size.
// Its names are swapped: "mae" is AbsRel, "mre" is SqRel, and the true MAE is "abs_".
#include <cstddef>
#include <cstdint>

namespace pagc::metrics {

struct DepthMetricOptions {
  double min_depth = 0.0;   // gt must be > this
  double max_depth = 10.0;  // and ≤ this
  bool clamp_prediction = false;  // UniFuse-style: pred clamped to [clamp_min, clamp_max]
  double clamp_min = 0.1, clamp_max = 10.0;
};

struct DepthMetrics {
  size_t count = 0;  // pixels in M
  double mae = 0, abs_rel = 0, sq_rel = 0, rmse = 0, rmse_log10 = 0, log10 = 0;
  double delta1 = 0, delta2 = 0, delta3 = 0;
};

// mask may be null (all pixels); any non-zero byte keeps the pixel.
template <class T>
DepthMetrics depth_metrics(const T* pred, const T* gt, const uint8_t* mask, size_t n,
                           const DepthMetricOptions& opt = {});

// Averages per-image standard metrics over images (HoHoNet/UniFuse aggregation).
class DepthMetricsAccumulator {
 public:
  void add(const DepthMetrics& m);  // images with an empty mask are skipped
  DepthMetrics mean() const;
  size_t images() const { return images_; }

 private:
  DepthMetrics sum_;
  size_t images_ = 0;
};

struct PanoFormerCompatMetrics {
  double abs_ = 0;     // true MAE
  double mae = 0;      // actually AbsRel
  double mre = 0;      // actually SqRel
  double abs_rel = 0, sq_rel = 0, rmse = 0, rmse_log = 0, log10 = 0;
  double a1 = 0, a2 = 0, a3 = 0;
};

// One batch: n_pixels = B·H·W values, mask null = all valid.
template <class T>
PanoFormerCompatMetrics panoformer_compat_metrics(const T* pred, const T* gt, const uint8_t* mask,
                                                  size_t n_pixels);

class PanoFormerCompatAccumulator {
 public:
  void add(const PanoFormerCompatMetrics& batch, size_t batch_size);
  PanoFormerCompatMetrics mean() const;
  size_t samples() const { return count_; }

 private:
  PanoFormerCompatMetrics sum_;
  size_t count_ = 0;
};

}  // namespace pagc::metrics
