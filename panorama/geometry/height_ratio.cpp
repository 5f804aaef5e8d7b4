#include "panorama/geometry/height_ratio.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::geometry {

double percentile_linear(std::vector<double> v, double p) {
  if (v.empty()) throw Error(ErrorKind::InvalidArgument, "percentile of an empty set");
  std::sort(v.begin(), v.end());
  const double pos = (static_cast<double>(v.size()) - 1.0) * p / 100.0;
  const size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= v.size()) return v.back();
  const double a = pos - static_cast<double>(i);
  return v[i] + a * (v[i + 1] - v[i]);
}

double trimmed_mean(const std::vector<double>& v, double p_lo, double p_hi) {
  const double lo = percentile_linear(v, p_lo), hi = percentile_linear(v, p_hi);
  double sum = 0.0;
  size_t n = 0;
  for (double x : v)
    if (lo <= x && x <= hi) { sum += x; ++n; }
  // lo ≤ hi always keeps at least the values at the percentile positions' neighbours; guard anyway.
  return n ? sum / static_cast<double>(n) : 0.5 * (lo + hi);
}

double median(std::vector<double> v) { return percentile_linear(std::move(v), 50.0); }

std::vector<double> floor_z_per_column(const double* phi_ceil, const double* phi_floor, int width,
                                       int height, double z0) {
  std::vector<double> z1(width);
  for (int x = 0; x < width; ++x) {
    const double pc = clamp_ceiling_latitude(phi_ceil[x], height);
    const double pf = clamp_floor_latitude(phi_floor[x], height);
    const double c0 = z0 / std::tan(-pc);
    z1[x] = -c0 * std::tan(pf);
  }
  return z1;
}

std::optional<HeightRatio> height_ratio_from_boundaries(const double* phi_ceil,
                                                        const double* phi_floor, int width,
                                                        int height) {
  std::vector<double> z1;
  z1.reserve(width);
  for (int x = 0; x < width; ++x) {
    if (!std::isfinite(phi_ceil[x]) || !std::isfinite(phi_floor[x])) continue;
    const double pc = clamp_ceiling_latitude(phi_ceil[x], height);
    const double pf = clamp_floor_latitude(phi_floor[x], height);
    z1.push_back(-(kHorizonNetZ0 / std::tan(-pc)) * std::tan(pf));
  }
  if (z1.empty()) return std::nullopt;
  HeightRatio r;
  r.z1 = trimmed_mean(z1);
  if (!std::isfinite(r.z1) || r.z1 >= 0.0) return std::nullopt;
  r.kappa = r.z0 / std::abs(r.z1);
  return r;
}

}  // namespace pagc::geometry
