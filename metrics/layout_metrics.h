#pragma once
// Layout metrics with HorizonNet eval_general semantics (docs/spec/GEOMETRY.md §6.2), per image:
//   floor polygons from the floor corners at an assumed camera height of 1.6 m
//   (ρ_k = 1.6/tan φ_f,k); 2D IoU = A∩/(A_dt + A_gt − A∩), exact for non-convex rooms
//   (geometry/polygon_intersection.h); room height h = |mean_k ρ_k tan(−φ_c,k) + 1.6|;
//   3D IoU = A∩·min(h) / (A_dt h_dt + A_gt h_gt − A∩ min(h)); layout RMSE and δ1 between the
//   layout depths of dt and gt (cor_2_1d boundaries, ρ = 1.6/tan φ_f, per-column ceiling
//   ρ·tan(−φ_c)), over all pixels, no mask.
// An invalid (non-simple) dt polygon scores 0; an invalid gt polygon is skipped.
// Reported as fractions; papers multiply IoU by 100.
#include <array>
#include <string>

#include "panorama/geometry/layout_corners.h"

namespace pagc::metrics {

struct LayoutMetrics {
  bool gt_valid = false;  // false: skip this image
  bool dt_valid = false;
  double iou2d = 0.0, iou3d = 0.0;
  double rmse = 0.0, delta1 = 0.0;  // layout depth, metres at the 1.6 m convention
  double h_dt = 0.0, h_gt = 0.0;    // room heights at that convention
  size_t gt_corners = 0;
};

LayoutMetrics evaluate_layout(const geometry::CornerLayout& dt, const geometry::CornerLayout& gt,
                              double camera_height = 1.6);

// Means over images, overall and by GT corner count (4, 6, 8, 10+, odd), as HorizonNet reports.
class LayoutMetricsAccumulator {
 public:
  static constexpr int kGroups = 5;
  static const char* group_name(int g);  // "4", "6", "8", "10+", "odd"
  static int group_of(size_t corners);

  void add(const LayoutMetrics& m);  // skipped when !m.gt_valid
  struct Means {
    size_t images = 0;
    double iou2d = 0, iou3d = 0, rmse = 0, delta1 = 0;
  };
  Means overall() const { return mean(all_); }
  Means group(int g) const { return mean(groups_[g]); }
  size_t skipped() const { return skipped_; }

 private:
  struct Sum {
    size_t n = 0;
    double iou2d = 0, iou3d = 0, rmse = 0, delta1 = 0;
  };
  static Means mean(const Sum& s);
  static void accumulate(Sum& s, const LayoutMetrics& m);
  Sum all_;
  std::array<Sum, kGroups> groups_{};
  size_t skipped_ = 0;
};

}  // namespace pagc::metrics
