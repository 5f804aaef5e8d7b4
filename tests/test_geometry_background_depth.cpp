// docs/spec/GEOMETRY.md §3 and §5 on the CPU reference: T4, T5, T9, T10, T11, column validity, fallbacks
// and fusion semantics.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/background_depth_ref.h"
#include "panorama/geometry/height_ratio.h"
#include "panorama/geometry/room_polygon.h"

using namespace pagc::geometry;

namespace {

constexpr int W = 1024, H = 512;
constexpr size_t N = static_cast<size_t>(W) * H;

// A room rendered exactly: D_p = analytic background depth, exact per-column boundaries,
// every pixel regular background.
struct Scene {
  AnalyticRoom room;
  PrismDepth truth;
  ColumnBoundaries bounds;
  std::vector<double> z_bg, z_ir;

  explicit Scene(AnalyticRoom r)
      : room(std::move(r)),
        truth(render_room_depth(room.plan, room.h_c, room.h_u, W, H)),
        bounds(render_boundaries(room.plan, room.h_c, room.h_u, W)),
        z_bg(N, 6.0),
        z_ir(N, -6.0) {}

  BackgroundDepthInputs<double> inputs() const {
    BackgroundDepthInputs<double> in;
    in.width = W;
    in.height = H;
    in.phi_ceil = bounds.phi_ceil.data();
    in.phi_floor = bounds.phi_floor.data();
    in.depth = truth.depth.data();
    in.z_bg = z_bg.data();
    in.z_ir = z_ir.data();
    return in;
  }
};

size_t at(int y, int x) { return static_cast<size_t>(y) * W + x; }

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

// T4: E1 and E2 recover h_c (and E1 h_u) from analytic depth to < 1e-9 m.
TEST(GeometryBackgroundDepth, T4_CameraHeightEstimatorsExact) {
  const Scene s(box_room());
  for (HeightEstimator e : {HeightEstimator::BoundaryPixel, HeightEstimator::Horizon}) {
    BackgroundDepthOptions opt;
    opt.estimator = e;
    opt.ceiling = CeilingMode::DepthBased;
    const auto r = compute_background_depth(s.inputs(), opt);
    EXPECT_EQ(r.valid_columns, W);
    ASSERT_TRUE(r.h_geo.has_value());
    EXPECT_NEAR(*r.h_geo, 1.5, 1e-9);
    EXPECT_EQ(r.height_source, HeightSource::GeometryOnly);
    EXPECT_NEAR(r.h_c, 1.5, 1e-9);
    ASSERT_TRUE(r.h_u_geo.has_value());
    EXPECT_NEAR(*r.h_u_geo, 1.3, 1e-9);
    EXPECT_EQ(r.ceiling_source, CeilingSource::Depth);
    for (int x = 0; x < W; ++x) ASSERT_NEAR(r.column_height[x], 1.5, 1e-9) << x;
  }
  // And on the L room, with its occlusion, for E1 (trimmed mean aggregate as well).
  const Scene l(l_room());
  BackgroundDepthOptions opt;
  opt.aggregate = HeightAggregate::TrimmedMean;
  const auto r = compute_background_depth(l.inputs(), opt);
  EXPECT_NEAR(r.h_c, 1.55, 1e-9);
  EXPECT_NEAR(r.h_u, 1.15, 1e-9);  // κ·h_c
}

// T5: κ from the BOX boundaries by HorizonNet's z1 trimmed mean.
TEST(GeometryBackgroundDepth, T5_KappaFromLayout) {
  const Scene s(box_room());
  const auto hr = height_ratio_from_boundaries(s.bounds.phi_ceil.data(), s.bounds.phi_floor.data(),
                                               W, H);
  ASSERT_TRUE(hr.has_value());
  EXPECT_NEAR(hr->kappa, 0.8666666667, 1e-9);
  EXPECT_NEAR(hr->z1, -57.6923077, 1e-7);
  // numpy percentile semantics: linear at (n−1)p/100
  EXPECT_DOUBLE_EQ(percentile_linear({1, 2, 3, 4}, 25.0), 1.75);
  EXPECT_DOUBLE_EQ(percentile_linear({4, 1, 3, 2, 10}, 75.0), 4.0);
  EXPECT_DOUBLE_EQ(trimmed_mean({1, 2, 3, 4, 100}), 3.0);  // keeps 2, 3, 4
}

// T9: in κ mode D_b scales exactly with h_c.
TEST(GeometryBackgroundDepth, T9_ScaleCovariance) {
  const Scene s(l_room());
  std::vector<double> all_ir(N, 3.0);  // no column usable: h_c = h_pose
  auto in = s.inputs();
  in.z_ir = all_ir.data();
  in.h_pose = 1.55;
  const auto a = compute_background_depth(in);
  const double k = 1.37;
  in.h_pose = 1.55 * k;
  const auto b = compute_background_depth(in);
  ASSERT_EQ(a.height_source, HeightSource::PoseOnly);
  double m = 0;
  for (size_t i = 0; i < N; ++i) {
    ASSERT_TRUE(a.background_valid[i] && b.background_valid[i]);
    m = std::max(m, std::abs(b.background_depth[i] - k * a.background_depth[i]) / b.background_depth[i]);
  }
  EXPECT_LT(m, 1e-14);
}

// T10: h_c = ½(h_pose + h_geo); fewer than N_min valid columns → h_c = h_pose.
TEST(GeometryBackgroundDepth, T10_CameraHeightFusion) {
  const Scene s(box_room());  // h_geo = 1.50
  auto in = s.inputs();
  in.h_pose = 1.46;
  const auto r = compute_background_depth(in);
  EXPECT_EQ(r.height_source, HeightSource::Fused);
  EXPECT_NEAR(r.h_c, 1.48, 1e-12);

  // Only 10 columns keep a regular horizon: 10 < 16.
  std::vector<double> zir(N, -4.0);
  for (int x = 10; x < W; ++x) zir[at(H / 2, x)] = 4.0;
  in.z_ir = zir.data();
  const auto p = compute_background_depth(in);
  EXPECT_EQ(p.valid_columns, 10);
  EXPECT_FALSE(p.h_geo.has_value());
  EXPECT_EQ(p.height_source, HeightSource::PoseOnly);
  EXPECT_DOUBLE_EQ(p.h_c, 1.46);
  // N_min is an option: with 10 allowed, the geometric estimate is used again.
  BackgroundDepthOptions opt;
  opt.min_valid_columns = 10;
  EXPECT_NEAR(compute_background_depth(in, opt).h_c, 1.48, 1e-12);

  // No pose decoder: h_geo alone; neither: no layout, w ≡ 0 and D_f = D_p.
  in.h_pose.reset();
  in.z_ir = s.z_ir.data();
  EXPECT_EQ(compute_background_depth(in).height_source, HeightSource::GeometryOnly);
  in.z_ir = zir.data();
  const auto none = compute_background_depth(in);
  EXPECT_EQ(none.height_source, HeightSource::None);
  EXPECT_FALSE(none.layout_valid);
  for (size_t i = 0; i < N; i += 997) {
    ASSERT_EQ(none.weight[i], 0.0);
    ASSERT_EQ(none.fused_depth[i], s.truth.depth[i]);
    ASSERT_EQ(none.background_depth[i], s.truth.depth[i]);
  }
}

// Column validity rule of §3.1: every sampled pixel regular background with a usable depth,
// boundary inside the clip range.
TEST(GeometryBackgroundDepth, ColumnValidityRule) {
  Scene s(box_room());
  std::vector<double> depth = s.truth.depth;
  std::vector<double> pf = s.bounds.phi_floor;
  auto yb = [&](int x) { return static_cast<int>(std::floor(row_of(pf[x], H))) + 1; };
  auto ya = [&](int x) { return static_cast<int>(std::ceil(row_of(s.bounds.phi_ceil[x], H))) - 1; };
  s.z_bg[at(yb(10), 10)] = -2.0;                 // B not background
  s.z_ir[at(H / 2 - 1, 20)] = 2.0;               // upper horizon row irregular
  depth[at(yb(30), 30)] = std::nan("");          // no depth at B
  depth[at(H / 2, 35)] = 0.0;                    // no depth on the horizon
  pf[40] = 0.001;                                // below the clip (1.5π/H = 0.0092)
  s.z_bg[at(ya(50), 50)] = -2.0;                 // A not background: matters for DepthBased only
  auto in = s.inputs();
  in.depth = depth.data();
  in.phi_floor = pf.data();
  const auto r = compute_background_depth(in);
  for (int x : {10, 20, 30, 35, 40}) EXPECT_EQ(r.column_valid[x], 0) << x;
  EXPECT_EQ(r.column_valid[50], 1);
  EXPECT_EQ(r.valid_columns, W - 5);
  EXPECT_NEAR(r.h_c, 1.5, 1e-9);  // the excluded columns could not bias it
  BackgroundDepthOptions opt;
  opt.ceiling = CeilingMode::DepthBased;
  const auto d = compute_background_depth(in, opt);
  EXPECT_EQ(d.column_valid[50], 0);
  EXPECT_EQ(d.valid_columns, W - 6);
  // E2 does not sample B: the columns excluded only for B come back.
  opt.ceiling = CeilingMode::Kappa;
  opt.estimator = HeightEstimator::Horizon;
  const auto e2 = compute_background_depth(in, opt);
  EXPECT_EQ(e2.column_valid[10], 1);
  EXPECT_EQ(e2.column_valid[30], 1);
  EXPECT_EQ(e2.column_valid[20], 0);
  EXPECT_NEAR(e2.h_c, 1.5, 1e-9);
}

// §3.2 fallbacks and options: κ undefined → ĥ_u; depth-based h_u with too few columns → κ;
// per-column ceiling (HorizonNet eval) and floor-driven ρ agree on a consistent layout.
TEST(GeometryBackgroundDepth, CeilingModesAndFallbacks) {
  const Scene s(box_room());
  // Polygon mode with undefined κ (no finite boundary): ĥ_u is used.
  std::vector<double> nan_w(W, std::nan(""));
  std::vector<double> rho_unit = wall_range_per_column(s.room.plan, W);
  for (double& v : rho_unit) v /= s.room.h_c;
  auto in = s.inputs();
  in.phi_ceil = nan_w.data();
  in.phi_floor = nan_w.data();
  in.wall_range_unit = rho_unit.data();
  in.h_pose = 1.5;
  in.h_u_pose = 1.3;
  const auto p = compute_background_depth(in);
  EXPECT_FALSE(p.kappa.has_value());
  EXPECT_EQ(p.ceiling_source, CeilingSource::Pose);
  EXPECT_EQ(p.height_source, HeightSource::PoseOnly);  // no boundary → no valid column
  EXPECT_LT(max_abs_diff(p.background_depth, s.truth.depth), 1e-12);
  in.h_u_pose.reset();
  EXPECT_FALSE(compute_background_depth(in).layout_valid);

  // DepthBased with too few columns falls back to κ·h_c.
  std::vector<double> zir(N, 4.0);
  auto in2 = s.inputs();
  in2.z_ir = zir.data();
  in2.h_pose = 1.5;
  BackgroundDepthOptions opt;
  opt.ceiling = CeilingMode::DepthBased;
  const auto q = compute_background_depth(in2, opt);
  EXPECT_EQ(q.ceiling_source, CeilingSource::Kappa);
  EXPECT_NEAR(q.h_u, 1.3, 1e-12);

  // Consistent layout: raw ceiling-driven = raw floor-driven = per-column = polygon = truth.
  auto in3 = s.inputs();
  for (auto [wall, ceil] : {std::pair{WallRangeSource::Ceiling, CeilingMode::Kappa},
                            std::pair{WallRangeSource::Floor, CeilingMode::Kappa},
                            std::pair{WallRangeSource::Floor, CeilingMode::PerColumn}}) {
    BackgroundDepthOptions o;
    o.wall_range = wall;
    o.ceiling = ceil;
    EXPECT_LT(max_abs_diff(compute_background_depth(in3, o).background_depth, s.truth.depth), 1e-12);
  }
  in3.wall_range_unit = rho_unit.data();
  const auto poly = compute_background_depth(in3);
  EXPECT_TRUE(poly.polygon_mode);
  EXPECT_LT(max_abs_diff(poly.background_depth, s.truth.depth), 1e-12);
}

// The reference accepts float buffers (the GPU's inputs); results agree with double inputs to
// the float rounding of the inputs.
TEST(GeometryBackgroundDepth, FloatInputs) {
  const Scene s(l_room());
  std::vector<float> pc(s.bounds.phi_ceil.begin(), s.bounds.phi_ceil.end());
  std::vector<float> pf(s.bounds.phi_floor.begin(), s.bounds.phi_floor.end());
  std::vector<float> d(s.truth.depth.begin(), s.truth.depth.end());
  std::vector<float> zb(N, 6.0f), zi(N, -6.0f);
  BackgroundDepthInputs<float> in;
  in.width = W;
  in.height = H;
  in.phi_ceil = pc.data();
  in.phi_floor = pf.data();
  in.depth = d.data();
  in.z_bg = zb.data();
  in.z_ir = zi.data();
  in.h_pose = 1.55;
  const auto r = compute_background_depth(in);
  EXPECT_NEAR(r.h_c, 1.55, 1e-6);
  double m = 0;
  for (size_t i = 0; i < N; ++i)
    m = std::max(m, std::abs(r.background_depth[i] - s.truth.depth[i]) / s.truth.depth[i]);
  EXPECT_LT(m, 1e-5);
}

// §5.1 fusion semantics.
TEST(GeometryBackgroundDepth, FusionSemantics) {
  Scene s(box_room());
  std::vector<double> dp(N);
  for (size_t i = 0; i < N; ++i) dp[i] = s.truth.depth[i] + 0.3;  // a prediction off by 30 cm
  // keep the E1 sampling pixels exact so h_c stays 1.5: only rows ≥ 420 (below every y_B, ≤ 402 here) move
  for (int y = 0; y < 420; ++y)
    for (int x = 0; x < W; ++x) dp[at(y, x)] = s.truth.depth[at(y, x)];
  const int x0 = 700;
  s.z_bg[at(440, x0)] = 0.0;      // σ = 0.5
  s.z_ir[at(441, x0)] = 0.5;      // irregular
  s.z_ir[at(442, x0)] = 0.0;      // σ(0) = 0.5 is not > 0.5: regular
  s.z_bg[at(443, x0)] = -1.0;     // σ = 0.2689
  s.z_bg[at(444, x0)] = -3.0;     // hardly background, and irregular: w = 0
  s.z_ir[at(444, x0)] = 1.0;
  auto in = s.inputs();
  in.depth = dp.data();
  const auto r = compute_background_depth(in);
  ASSERT_NEAR(r.h_c, 1.5, 1e-12);
  const double db = s.truth.depth[at(440, x0)];
  EXPECT_NEAR(r.weight[at(440, x0)], 0.5, 1e-15);
  EXPECT_NEAR(r.fused_depth[at(440, x0)], 0.5 * db + 0.5 * dp[at(440, x0)], 1e-12);
  EXPECT_EQ(r.weight[at(441, x0)], 0.0);
  EXPECT_EQ(r.fused_depth[at(441, x0)], dp[at(441, x0)]);
  EXPECT_NEAR(r.weight[at(442, x0)], 1.0 / (1.0 + std::exp(-6.0)), 1e-15);
  EXPECT_NEAR(r.weight[at(443, x0)], 1.0 / (1.0 + std::exp(1.0)), 1e-15);
  EXPECT_EQ(r.weight[at(444, x0)], 0.0);
  const size_t i5 = at(445, x0);
  EXPECT_NEAR(r.fused_depth[i5], r.weight[i5] * s.truth.depth[i5] + (1 - r.weight[i5]) * dp[i5], 1e-12);
  // w_max (RGCNet's σ/2)
  BackgroundDepthOptions half;
  half.w_max = 0.5;
  EXPECT_NEAR(compute_background_depth(in, half).weight[at(440, x0)], 0.25, 1e-15);
  // No masks at all: w = 1, D_f = D_b.
  auto nomask = in;
  nomask.z_bg = nullptr;
  nomask.z_ir = nullptr;
  const auto u = compute_background_depth(nomask);
  EXPECT_EQ(u.weight[i5], 1.0);
  EXPECT_NEAR(u.fused_depth[i5], s.truth.depth[i5], 1e-12);

  // Invalid D_b → w = 0, D_b := D_p, D_f = D_p; never NaN or ∞.
  BackgroundDepthOptions near;
  near.depth_max = 2.0;  // every pixel farther than 2 m is invalid
  const auto v = compute_background_depth(in, near);
  size_t invalid = 0;
  for (size_t i = 0; i < N; ++i) {
    ASSERT_TRUE(std::isfinite(v.fused_depth[i]));
    if (!v.background_valid[i]) {
      ++invalid;
      ASSERT_EQ(v.weight[i], 0.0);
      ASSERT_EQ(v.background_depth[i], dp[i]);
      ASSERT_EQ(v.fused_depth[i], dp[i]);
    }
  }
  EXPECT_GT(invalid, N / 4);
  // A column without a wall hit (polygon not around the camera) is invalid in every row.
  FloorPlan away = {{1.0, 1.0}, {3.0, 1.0}, {3.0, 3.0}, {1.0, 3.0}};
  std::vector<double> rho_unit = wall_range_per_column(away, W);
  auto in2 = in;
  in2.wall_range_unit = rho_unit.data();
  const auto w2 = compute_background_depth(in2);
  for (int y = 0; y < H; y += 7) {
    ASSERT_EQ(w2.background_valid[at(y, 0)], 0);
    ASSERT_EQ(w2.fused_depth[at(y, 0)], dp[at(y, 0)]);
  }
}

// T11: regression guards. Each known-wrong formula is implemented here and shown to fall
// outside the tolerance that the implementation meets.
TEST(GeometryBackgroundDepth, T11_RegressionGuards) {
  const Scene s(box_room());
  const auto r = compute_background_depth(s.inputs());
  const double tol_h = 1e-9;  // T4
  ASSERT_NEAR(r.h_c, 1.5, tol_h);

  // (a) The paper's eq. 2 angle without the +0.5 pixel centre, φ = π(y/H − 0.5), sampled at the
  //     row nearest the floor boundary: mean bias ≈ −1.0 cm, up to 2.6 cm (§1.1).
  double sum = 0, worst = 0;
  for (int x = 0; x < W; ++x) {
    const int y = static_cast<int>(std::lround(row_of(s.bounds.phi_floor[x], H)));
    const double h = s.truth.at(y, x) * std::sin(kPi * (static_cast<double>(y) / H - 0.5));
    sum += h - 1.5;
    worst = std::max(worst, std::abs(h - 1.5));
  }
  const double bias = sum / W;
  EXPECT_GT(std::abs(bias), 1000 * tol_h);
  EXPECT_NEAR(bias, -0.010, 0.002);
  EXPECT_NEAR(worst, 0.026, 0.002);

  // (b) Floor depth h/φ instead of h/sin φ: ≥ 4 % wrong at φ = 30°.
  const int y30 = static_cast<int>(std::lround(row_of(30.0 * kPi / 180.0, H)));
  const double phi30 = latitude(y30, H);
  const double right = 1.5 / std::sin(phi30), wrong = 1.5 / phi30;
  // x = 512 looks at the far z wall (3.1 m); at 30° down the ray meets the floor first.
  ASSERT_EQ(s.truth.label[at(y30, 512)], SurfaceLabel::Floor);
  EXPECT_NEAR(r.background_depth[at(y30, 512)], right, 1e-9);
  EXPECT_GT(std::abs(wrong - right) / right, 0.04);

  // (c) Wall depth ρ·cos φ instead of ρ/cos φ: gives depths shorter than the perpendicular
  //     distance ρ_⊥ = 1.2 m to the x_min wall, which no point of that wall can have.
  const int xw = 256;  // θ = −π/2 + π/W: facing the x_min wall
  const double rho = r.rho[xw];
  int below_perp_wrong = 0, below_perp_right = 0;
  for (int y = 0; y < H; ++y) {
    if (s.truth.label[at(y, xw)] != SurfaceLabel::Wall) continue;
    const double c = std::cos(latitude(y, H));
    below_perp_wrong += rho * c < 1.2 - 1e-9;
    below_perp_right += r.background_depth[at(y, xw)] < 1.2 - 1e-9;
  }
  EXPECT_EQ(below_perp_right, 0);
  EXPECT_GT(below_perp_wrong, 100);
}
