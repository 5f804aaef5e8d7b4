#include "metrics/layout_metrics.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "panorama/geometry/polygon_intersection.h"
#include "panorama/geometry/prism_depth.h"

namespace pagc::metrics {
namespace {

using geometry::CornerLayout;

geometry::Polygon2 floor_polygon(const CornerLayout& l, double ch) {
  return geometry::floor_plan_from_corners(l, ch);
}

double room_height(const CornerLayout& l, double ch) {
  double s = 0.0;
  for (const auto& c : l.corners) {
    const double rho = ch / std::tan(geometry::latitude(c.y_floor, l.height));
    s += rho * std::tan(-geometry::latitude(c.y_ceil, l.height));
  }
  return std::abs(s / static_cast<double>(l.corners.size()) + ch);
}

std::vector<double> layout_depth(const CornerLayout& l, double ch) {
  const auto b = geometry::boundaries_from_corners(l);
  const int w = l.width;
  std::vector<double> rho(w), hu(w);
  for (int x = 0; x < w; ++x) {
    rho[x] = ch / std::tan(b.phi_floor[x]);
    hu[x] = std::abs(rho[x] * std::tan(b.phi_ceil[x]));
  }
  return geometry::render_prism_depth(rho, ch, ch, hu, l.height).depth;
}

}  // namespace

LayoutMetrics evaluate_layout(const CornerLayout& dt, const CornerLayout& gt, double ch) {
  if (dt.width != gt.width || dt.height != gt.height)
    throw Error(ErrorKind::InvalidArgument, "evaluate_layout: dt and gt sizes differ");
  LayoutMetrics m;
  m.gt_corners = gt.corners.size();
  if (gt.corners.size() < 3) return m;
  const auto pg = floor_polygon(gt, ch);
  m.gt_valid = geometry::is_simple_polygon(pg);
  if (!m.gt_valid) return m;
  m.h_gt = room_height(gt, ch);
  if (dt.corners.size() >= 3) {
    const auto pd = floor_polygon(dt, ch);
    m.dt_valid = geometry::is_simple_polygon(pd);
    if (m.dt_valid) {
      m.h_dt = room_height(dt, ch);
      const double a_dt = geometry::polygon_area(pd), a_gt = geometry::polygon_area(pg);
      const double a_in = geometry::intersection_area(pd, pg);
      m.iou2d = a_in / (a_dt + a_gt - a_in);
      const double hmin = std::min(m.h_dt, m.h_gt);
      m.iou3d = a_in * hmin / (a_dt * m.h_dt + a_gt * m.h_gt - a_in * hmin);
    }
    const auto d_dt = layout_depth(dt, ch), d_gt = layout_depth(gt, ch);
    double sq = 0.0;
    size_t ok = 0;
    for (size_t i = 0; i < d_gt.size(); ++i) {
      const double e = d_dt[i] - d_gt[i];
      sq += e * e;
      ok += std::max(d_dt[i] / d_gt[i], d_gt[i] / d_dt[i]) < 1.25;
    }
    m.rmse = std::sqrt(sq / static_cast<double>(d_gt.size()));
    m.delta1 = static_cast<double>(ok) / static_cast<double>(d_gt.size());
  }
  return m;
}

const char* LayoutMetricsAccumulator::group_name(int g) {
  static const char* names[kGroups] = {"4", "6", "8", "10+", "odd"};
  return names[g];
}

int LayoutMetricsAccumulator::group_of(size_t n) {
  if (n % 2) return 4;
  if (n <= 4) return 0;
  if (n == 6) return 1;
  if (n == 8) return 2;
  return 3;
}

void LayoutMetricsAccumulator::accumulate(Sum& s, const LayoutMetrics& m) {
  ++s.n;
  s.iou2d += m.iou2d;
  s.iou3d += m.iou3d;
  s.rmse += m.rmse;
  s.delta1 += m.delta1;
}

void LayoutMetricsAccumulator::add(const LayoutMetrics& m) {
  if (!m.gt_valid) {
    ++skipped_;
    return;
  }
  accumulate(all_, m);
  accumulate(groups_[group_of(m.gt_corners)], m);
}

LayoutMetricsAccumulator::Means LayoutMetricsAccumulator::mean(const Sum& s) {
  Means r;
  r.images = s.n;
  if (!s.n) return r;
  const double k = static_cast<double>(s.n);
  r.iou2d = s.iou2d / k;
  r.iou3d = s.iou3d / k;
  r.rmse = s.rmse / k;
  r.delta1 = s.delta1 / k;
  return r;
}

}  // namespace pagc::metrics
