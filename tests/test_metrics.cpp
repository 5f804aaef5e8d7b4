// docs/spec/GEOMETRY.md §6: depth metrics (standard and PanoFormer-compat), layout IoU (2D/3D, non-convex),
// layout RMSE/δ1, binary mIoU, camera-height error.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/polygon_intersection.h"
#include "metrics/camera_height_error.h"
#include "metrics/depth_metrics.h"
#include "metrics/layout_metrics.h"
#include "metrics/segmentation_iou.h"

using namespace pagc;
using geometry::Polygon2;

// §6.1.3 worked example: gt = [1, 2, 0 (invalid), 4], pred = [1.1, 1.8, 3.0, 5.0].
TEST(Metrics, DepthWorkedExampleStandardAndCompat) {
  const std::vector<double> gt = {1.0, 2.0, 0.0, 4.0}, pred = {1.1, 1.8, 3.0, 5.0};
  const metrics::DepthMetrics s = metrics::depth_metrics(pred.data(), gt.data(), nullptr, 4);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.mae, 0.433333, 1e-6);
  EXPECT_NEAR(s.abs_rel, 0.15, 1e-12);
  EXPECT_NEAR(s.sq_rel, 0.093333, 1e-6);
  EXPECT_NEAR(s.rmse, 0.591608, 1e-6);
  EXPECT_NEAR(s.delta1, 2.0 / 3.0, 1e-12);  // 5/4 = 1.25 is not < 1.25
  EXPECT_NEAR(s.delta2, 1.0, 1e-12);
  EXPECT_NEAR(s.rmse_log10,
              std::sqrt((std::pow(std::log10(1.1), 2) + std::pow(std::log10(0.9), 2) +
                         std::pow(std::log10(1.25), 2)) / 3),
              1e-12);

  const std::vector<uint8_t> mask = {1, 1, 0, 1};
  const metrics::PanoFormerCompatMetrics c =
      metrics::panoformer_compat_metrics(pred.data(), gt.data(), mask.data(), 4);
  EXPECT_NEAR(c.abs_, 0.325, 1e-12);
  EXPECT_NEAR(c.mae, 0.1125, 1e-12);  // named "mae", is AbsRel
  EXPECT_NEAR(c.mre, 0.07, 1e-12);    // named "mre", is SqRel
  EXPECT_NEAR(c.rmse, 0.512348, 1e-6);
  EXPECT_NEAR(c.a1, 0.75, 1e-12);
  // Valid fraction f = 3/4: compat = f·standard for means, √f·RMSE, 1 − f(1 − δ).
  EXPECT_NEAR(c.abs_, 0.75 * s.mae, 1e-12);
  EXPECT_NEAR(c.rmse, std::sqrt(0.75) * s.rmse, 1e-12);
  EXPECT_NEAR(c.a1, 1 - 0.75 * (1 - s.delta1), 1e-12);

  // Mask: gt beyond 10 m, non-finite and explicitly masked pixels are left out.
  const std::vector<double> gt2 = {1.0, 10.5, std::nan(""), 2.0}, p2 = {1.0, 1.0, 1.0, 3.0};
  const std::vector<uint8_t> m2 = {1, 1, 1, 0};
  EXPECT_EQ(metrics::depth_metrics(p2.data(), gt2.data(), m2.data(), 4).count, 1u);
  EXPECT_EQ(metrics::depth_metrics(p2.data(), gt2.data(), nullptr, 4).count, 2u);
}

TEST(Metrics, DepthAccumulators) {
  metrics::DepthMetricsAccumulator acc;
  metrics::DepthMetrics a, b, empty;
  a.count = 10;
  a.rmse = 0.2;
  a.delta1 = 0.9;
  b.count = 1000;
  b.rmse = 0.4;
  b.delta1 = 0.7;
  acc.add(a);
  acc.add(b);
  acc.add(empty);  // skipped
  EXPECT_EQ(acc.images(), 2u);
  EXPECT_NEAR(acc.mean().rmse, 0.3, 1e-15);  // per image, not per pixel
  EXPECT_NEAR(acc.mean().delta1, 0.8, 1e-15);

  metrics::PanoFormerCompatAccumulator pf;
  metrics::PanoFormerCompatMetrics x, y;
  x.rmse = 1.0;
  y.rmse = 2.0;
  pf.add(x, 1);
  pf.add(y, 3);  // weighted by batch size
  EXPECT_NEAR(pf.mean().rmse, 1.75, 1e-15);
}

TEST(Metrics, PolygonIntersectionNonConvex) {
  const Polygon2 l = {{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}};
  const Polygon2 sq = {{0, 0}, {6, 0}, {6, 6}, {0, 6}};
  Polygon2 l_shift;
  for (const auto& v : l) l_shift.emplace_back(v.x() + 1, v.y());
  EXPECT_NEAR(geometry::polygon_area(l), 27.0, 1e-12);
  EXPECT_NEAR(geometry::intersection_area(l, sq), 27.0, 1e-12);
  // L ∩ (L shifted by 1 m) = [1,6]×[0,3] ∪ [1,3]×[3,6] = 21 m²
  EXPECT_NEAR(geometry::intersection_area(l, l_shift), 21.0, 1e-12);
  // orientation does not matter
  Polygon2 rev(l_shift.rbegin(), l_shift.rend());
  EXPECT_NEAR(geometry::intersection_area(rev, l), 21.0, 1e-12);
  // a U shape against a bar crossing both prongs: two separate pieces
  const Polygon2 u = {{0, 0}, {5, 0}, {5, 5}, {4, 5}, {4, 1}, {1, 1}, {1, 5}, {0, 5}};
  const Polygon2 bar = {{-1, 3}, {6, 3}, {6, 4}, {-1, 4}};
  EXPECT_NEAR(geometry::intersection_area(u, bar), 2.0, 1e-12);
  // disjoint, and collinear vertices
  const Polygon2 far = {{10, 10}, {11, 10}, {11, 11}, {10, 11}};
  EXPECT_NEAR(geometry::intersection_area(l, far), 0.0, 1e-15);
  const Polygon2 sq_collinear = {{0, 0}, {3, 0}, {6, 0}, {6, 6}, {0, 6}, {0, 3}};
  EXPECT_NEAR(geometry::intersection_area(sq_collinear, l), 27.0, 1e-12);
  // validity
  EXPECT_TRUE(geometry::is_simple_polygon(l));
  EXPECT_FALSE(geometry::is_simple_polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // bow-tie
  EXPECT_FALSE(geometry::is_simple_polygon({{0, 0}, {1, 0}, {2, 0}}));          // no area
}

// §6.2 test vector: GT = BOX at h_c 1.6, h_u 1.3; dt = BOX widened to x_max = 3.0, h_u 1.2.
TEST(Metrics, LayoutIoUTestVector) {
  constexpr int W = 1024, H = 512;
  const geometry::FloorPlan box = geometry::box_room().plan;
  const geometry::FloorPlan wide = {{-1.2, -1.9}, {3.0, -1.9}, {3.0, 3.1}, {-1.2, 3.1}};
  const auto gt = geometry::corners_from_floor_plan(box, 1.6, 1.3, W, H);
  const auto dt = geometry::corners_from_floor_plan(wide, 1.6, 1.2, W, H);
  const metrics::LayoutMetrics m = metrics::evaluate_layout(dt, gt);
  ASSERT_TRUE(m.gt_valid);
  ASSERT_TRUE(m.dt_valid);
  EXPECT_NEAR(m.iou2d, 0.952381, 1e-6);
  EXPECT_NEAR(m.iou2d, 20.0 / 21.0, 1e-12);
  EXPECT_NEAR(m.iou3d, 0.921053, 1e-6);
  EXPECT_NEAR(m.iou3d, 56.0 / 60.8, 1e-12);
  EXPECT_NEAR(m.h_gt, 2.9, 1e-12);
  EXPECT_NEAR(m.h_dt, 2.8, 1e-12);
  EXPECT_NEAR(m.rmse, 0.094706, 1e-6);
  EXPECT_EQ(m.delta1, 1.0);
  // identical layouts
  const metrics::LayoutMetrics same = metrics::evaluate_layout(gt, gt);
  EXPECT_NEAR(same.iou2d, 1.0, 1e-12);
  EXPECT_NEAR(same.iou3d, 1.0, 1e-12);
  EXPECT_NEAR(same.rmse, 0.0, 1e-12);
}

TEST(Metrics, LayoutIoUNonConvexAndInvalid) {
  constexpr int W = 1024, H = 512;
  const geometry::AnalyticRoom l = geometry::l_room();
  // Camera-centric L and the full 6×6 square around it (same camera): IoU = 27/36.
  const geometry::FloorPlan square = {{-4.4, -1.3}, {1.6, -1.3}, {1.6, 4.7}, {-4.4, 4.7}};
  const auto gt = geometry::corners_from_floor_plan(l.plan, 1.6, 1.2, W, H);
  const auto dt = geometry::corners_from_floor_plan(square, 1.6, 1.2, W, H);
  const metrics::LayoutMetrics m = metrics::evaluate_layout(dt, gt);
  EXPECT_NEAR(m.iou2d, 0.75, 1e-9);
  EXPECT_NEAR(m.iou3d, 0.75, 1e-9);  // same height
  EXPECT_EQ(m.gt_corners, 6u);

  // A self-intersecting dt scores 0; a self-intersecting gt is skipped.
  geometry::CornerLayout bad = dt;
  std::swap(bad.corners[1], bad.corners[2]);
  const metrics::LayoutMetrics z = metrics::evaluate_layout(bad, gt);
  EXPECT_TRUE(z.gt_valid);
  EXPECT_FALSE(z.dt_valid);
  EXPECT_EQ(z.iou2d, 0.0);
  EXPECT_EQ(z.iou3d, 0.0);
  const metrics::LayoutMetrics skip = metrics::evaluate_layout(dt, bad);
  EXPECT_FALSE(skip.gt_valid);

  metrics::LayoutMetricsAccumulator acc;
  acc.add(m);
  acc.add(z);
  acc.add(skip);
  acc.add(metrics::evaluate_layout(gt, gt));
  EXPECT_EQ(acc.skipped(), 1u);
  EXPECT_EQ(acc.overall().images, 3u);
  EXPECT_NEAR(acc.overall().iou2d, (0.75 + 0.0 + 1.0) / 3, 1e-9);
  EXPECT_EQ(acc.group(1).images, 3u);  // all three GTs have 6 corners
  EXPECT_EQ(acc.group(0).images, 0u);
  EXPECT_STREQ(metrics::LayoutMetricsAccumulator::group_name(3), "10+");
  EXPECT_EQ(metrics::LayoutMetricsAccumulator::group_of(12), 3);
  EXPECT_EQ(metrics::LayoutMetricsAccumulator::group_of(5), 4);
}

TEST(Metrics, BinaryMIoU) {
  metrics::BinaryIoUAccumulator acc;
  const std::vector<uint8_t> gt1 = {0, 0, 1, 1, 1, 255}, p1 = {0, 1, 1, 1, 0, 1};
  acc.add(p1.data(), gt1.data(), gt1.size());
  EXPECT_NEAR(acc.iou(0), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(acc.iou(1), 0.5, 1e-15);
  EXPECT_NEAR(acc.miou(), 5.0 / 12.0, 1e-15);
  const std::vector<uint8_t> gt2 = {1, 1};
  const std::vector<float> z2 = {0.3f, 2.0f};  // logits: σ > 0.5 ⇔ z > 0
  acc.add_logits(z2.data(), gt2.data(), gt2.size());
  EXPECT_NEAR(acc.iou(0), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(acc.iou(1), 4.0 / 6.0, 1e-15);
  EXPECT_NEAR(acc.miou(), 0.5, 1e-15);
  // per image: 5/12, and 1.0 for the image where class 0 never occurs
  EXPECT_NEAR(acc.miou_per_image(), 0.5 * (5.0 / 12.0 + 1.0), 1e-15);
  EXPECT_EQ(acc.images(), 2u);
}

TEST(Metrics, CameraHeightError) {
  metrics::CameraHeightErrorAccumulator acc;
  acc.add(1.48, 1.50);
  acc.add(1.63, 1.60);
  acc.add(std::nan(""), 1.5);
  EXPECT_EQ(acc.count(), 2u);
  EXPECT_EQ(acc.skipped(), 1u);
  EXPECT_NEAR(acc.mean_abs_error(), 0.025, 1e-12);
  EXPECT_NEAR(acc.max_abs_error(), 0.03, 1e-12);
}
