// Metric scale from a known camera height (api/metric_scale.h): the factor, refusal of
// an undefined estimate, and which Result fields scale. Host only.
// pagc-sanitize: host arithmetic
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "api/metric_scale.h"

using namespace pagc;

namespace {

void expect_invalid(double estimated, double known, const char* needle) {
  try {
    metric_scale_factor(estimated, known);
    ADD_FAILURE() << "no Error for " << estimated << ", " << known;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

}  // namespace

TEST(MetricScale, FactorIsGivenOverEstimated) {
  EXPECT_DOUBLE_EQ(metric_scale_factor(1.25, 1.5), 1.2);
  EXPECT_DOUBLE_EQ(metric_scale_factor(1.6, 1.6), 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(nan, 1.5, "estimated camera height is undefined");
  expect_invalid(0.0, 1.5, "estimated camera height is undefined");
  expect_invalid(1.5, 0.0, "must be a finite number > 0");
  expect_invalid(1.5, std::numeric_limits<double>::infinity(), "must be a finite number > 0");
}

TEST(MetricScale, ScalesEveryMetricFieldAndNothingElse) {
  Result r;
  r.predicted_depth = {1.0f, 2.5f, 0.0f};
  r.fused_depth = {1.5f, 3.0f, 4.0f};
  r.background_depth = {2.0f, 2.0f, 7.0f};
  r.background_valid = {1.0f, 0.0f, 1.0f};
  r.fusion_weight = {0.25f, 0.0f, 0.5f};
  r.background_prob = {0.9f, 0.1f, 0.5f};
  r.camera_height = 1.4;
  r.ceiling_distance = 1.2;
  r.pose_camera_height = 1.3;
  r.pose_ceiling_distance = 1.1;
  r.geometric_camera_height = 1.5;
  r.kappa = 1.2 / 1.4;
  const double s = metric_scale_factor(r.camera_height, 1.75);  // 1.25
  apply_metric_scale(r, s);
  // Depths: float storage, so within one float rounding (relative 6e-8) of the double product.
  const std::vector<float> pred = {1.25f, 3.125f, 0.0f}, fused = {1.875f, 3.75f, 5.0f}, bg = {2.5f, 2.5f, 8.75f};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.predicted_depth[i], pred[i], 1e-7 * pred[i]);
    EXPECT_NEAR(r.fused_depth[i], fused[i], 1e-7 * fused[i]);
    EXPECT_NEAR(r.background_depth[i], bg[i], 1e-7 * bg[i]);
  }
  EXPECT_DOUBLE_EQ(r.camera_height, 1.75);
  EXPECT_DOUBLE_EQ(r.ceiling_distance, 1.5);
  EXPECT_DOUBLE_EQ(*r.pose_camera_height, 1.625);
  EXPECT_DOUBLE_EQ(*r.pose_ceiling_distance, 1.375);
  EXPECT_DOUBLE_EQ(*r.geometric_camera_height, 1.875);
  EXPECT_FALSE(r.geometric_ceiling_distance.has_value());
  EXPECT_DOUBLE_EQ(*r.kappa, 1.2 / 1.4);  // a ratio: unchanged
  EXPECT_EQ(r.background_valid, (std::vector<float>{1.0f, 0.0f, 1.0f}));
  EXPECT_EQ(r.fusion_weight, (std::vector<float>{0.25f, 0.0f, 0.5f}));
  EXPECT_EQ(r.background_prob, (std::vector<float>{0.9f, 0.1f, 0.5f}));
}
