#include "metrics/depth_metrics.h"

#include <algorithm>
#include <cmath>

namespace pagc::metrics {

template <class T>
DepthMetrics depth_metrics(const T* pred, const T* gt, const uint8_t* mask, size_t n,
                           const DepthMetricOptions& opt) {
  DepthMetrics m;
  double s_abs = 0, s_rel = 0, s_sq_rel = 0, s_sq = 0, s_log_sq = 0, s_log = 0;
  size_t d1 = 0, d2 = 0, d3 = 0;
  const double t1 = 1.25, t2 = 1.25 * 1.25, t3 = 1.25 * 1.25 * 1.25;
  for (size_t i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    const double g = static_cast<double>(gt[i]);
    if (!std::isfinite(g) || !(g > opt.min_depth) || !(g <= opt.max_depth)) continue;
    double p = static_cast<double>(pred[i]);
    if (opt.clamp_prediction) p = std::clamp(p, opt.clamp_min, opt.clamp_max);
    const double e = p - g;
    s_abs += std::abs(e);
    s_rel += std::abs(e) / g;
    s_sq_rel += e * e / g;
    s_sq += e * e;
    const double le = std::log10(p) - std::log10(g);
    s_log_sq += le * le;
    s_log += std::abs(le);
    const double ratio = std::max(p / g, g / p);
    d1 += ratio < t1;
    d2 += ratio < t2;
    d3 += ratio < t3;
    ++m.count;
  }
  if (m.count == 0) return m;
  const double k = static_cast<double>(m.count);
  m.mae = s_abs / k;
  m.abs_rel = s_rel / k;
  m.sq_rel = s_sq_rel / k;
  m.rmse = std::sqrt(s_sq / k);
  m.rmse_log10 = std::sqrt(s_log_sq / k);
  m.log10 = s_log / k;
  m.delta1 = d1 / k;
  m.delta2 = d2 / k;
  m.delta3 = d3 / k;
  return m;
}

void DepthMetricsAccumulator::add(const DepthMetrics& m) {
  if (m.count == 0) return;
  sum_.count += m.count;
  sum_.mae += m.mae;
  sum_.abs_rel += m.abs_rel;
  sum_.sq_rel += m.sq_rel;
  sum_.rmse += m.rmse;
  sum_.rmse_log10 += m.rmse_log10;
  sum_.log10 += m.log10;
  sum_.delta1 += m.delta1;
  sum_.delta2 += m.delta2;
  sum_.delta3 += m.delta3;
  ++images_;
}

DepthMetrics DepthMetricsAccumulator::mean() const {
  DepthMetrics m = sum_;
  if (images_ == 0) return m;
  const double k = static_cast<double>(images_);
  m.mae /= k;
  m.abs_rel /= k;
  m.sq_rel /= k;
  m.rmse /= k;
  m.rmse_log10 /= k;
  m.log10 /= k;
  m.delta1 /= k;
  m.delta2 /= k;
  m.delta3 /= k;
  return m;
}

template <class T>
PanoFormerCompatMetrics panoformer_compat_metrics(const T* pred, const T* gt, const uint8_t* mask,
                                                  size_t n) {
  PanoFormerCompatMetrics m;
  if (n == 0) return m;
  double s_abs = 0, s_rel = 0, s_sq_rel = 0, s_sq = 0, s_log_sq = 0, s_log = 0;
  size_t a1 = 0, a2 = 0, a3 = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool keep = !mask || mask[i];
    const double g = std::clamp(keep ? static_cast<double>(gt[i]) : 0.0, 0.1, 16.0);
    const double p = std::clamp(keep ? static_cast<double>(pred[i]) : 0.0, 0.1, 16.0);
    const double ratio = std::max(g / p, p / g);
    a1 += ratio < 1.25;
    a2 += ratio < 1.25 * 1.25;
    a3 += ratio < 1.25 * 1.25 * 1.25;
    const double e = g - p;
    s_sq += e * e;
    const double le = std::log10(g) - std::log10(p);
    s_log_sq += le * le;
    s_log += std::abs(le);
    s_abs += std::abs(e);
    s_rel += std::abs(e) / g;
    s_sq_rel += e * e / g;
  }
  const double k = static_cast<double>(n);
  m.a1 = a1 / k;
  m.a2 = a2 / k;
  m.a3 = a3 / k;
  m.rmse = std::sqrt(s_sq / k);
  m.rmse_log = std::sqrt(s_log_sq / k);
  m.abs_ = s_abs / k;
  m.abs_rel = s_rel / k;
  m.sq_rel = s_sq_rel / k;
  m.log10 = s_log / k;
  m.mae = m.abs_rel;
  m.mre = m.sq_rel;
  return m;
}

void PanoFormerCompatAccumulator::add(const PanoFormerCompatMetrics& b, size_t n) {
  const double w = static_cast<double>(n);
  sum_.abs_ += w * b.abs_;
  sum_.mae += w * b.mae;
  sum_.mre += w * b.mre;
  sum_.abs_rel += w * b.abs_rel;
  sum_.sq_rel += w * b.sq_rel;
  sum_.rmse += w * b.rmse;
  sum_.rmse_log += w * b.rmse_log;
  sum_.log10 += w * b.log10;
  sum_.a1 += w * b.a1;
  sum_.a2 += w * b.a2;
  sum_.a3 += w * b.a3;
  count_ += n;
}

PanoFormerCompatMetrics PanoFormerCompatAccumulator::mean() const {
  PanoFormerCompatMetrics m = sum_;
  if (count_ == 0) return m;
  const double k = static_cast<double>(count_);
  for (double* v : {&m.abs_, &m.mae, &m.mre, &m.abs_rel, &m.sq_rel, &m.rmse, &m.rmse_log,
                    &m.log10, &m.a1, &m.a2, &m.a3})
    *v /= k;
  return m;
}

template DepthMetrics depth_metrics<float>(const float*, const float*, const uint8_t*, size_t,
                                           const DepthMetricOptions&);
template DepthMetrics depth_metrics<double>(const double*, const double*, const uint8_t*, size_t,
                                            const DepthMetricOptions&);
template PanoFormerCompatMetrics panoformer_compat_metrics<float>(const float*, const float*,
                                                                  const uint8_t*, size_t);
template PanoFormerCompatMetrics panoformer_compat_metrics<double>(const double*, const double*,
                                                                   const uint8_t*, size_t);

}  // namespace pagc::metrics
