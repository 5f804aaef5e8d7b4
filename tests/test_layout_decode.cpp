// docs/spec/GEOMETRY.md §2.4: Manhattan layout decoding (T6), peaks, votes, fallbacks, corner formats.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "base/error.h"
#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/background_depth_ref.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/layout_decode.h"

using namespace pagc::geometry;

namespace {

constexpr int W = 1024, H = 512;

// HorizonNet's corner target 0.96^dist (wrap-aware distance to the nearest listed corner column),
// as logits.
std::vector<double> corner_logits(const std::vector<double>& corner_x, double scale = 1.0) {
  std::vector<double> z(W);
  for (int x = 0; x < W; ++x) {
    double d = 1e9;
    for (double c : corner_x) {
      const double a = std::abs(x - c);
      d = std::min({d, a, W - a});
    }
    const double p = std::min(scale * std::pow(0.96, d), 1.0 - 1e-9);
    z[x] = std::log(p / (1.0 - p));
  }
  return z;
}

std::vector<double> xs_of(const CornerLayout& c) {
  std::vector<double> v;
  for (const auto& k : c.corners) v.push_back(k.x);
  return v;
}

// Distance from each expected vertex to the nearest decoded vertex.
double max_vertex_error(const FloorPlan& got, const FloorPlan& want) {
  double m = 0;
  for (const auto& w : want) {
    double d = 1e9;
    for (const auto& g : got) d = std::min(d, (g - w).norm());
    m = std::max(m, d);
  }
  return m;
}

}  // namespace

// T6: exact BOX boundaries + exact peak columns → corners within 0.01 px, walls within 1 mm.
TEST(LayoutDecode, T6_ManhattanBox) {
  const AnalyticRoom box = box_room();
  const ColumnBoundaries b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  const CornerLayout gt = corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H);
  const std::vector<double> z = corner_logits(xs_of(gt));
  for (LayoutDecodeMode mode : {LayoutDecodeMode::General, LayoutDecodeMode::Cuboid}) {
    LayoutDecodeOptions opt;
    opt.mode = mode;
    const LayoutDecodeResult r =
        decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H, opt);
    ASSERT_TRUE(r.valid) << r.note;
    EXPECT_EQ(r.cuboid, mode == LayoutDecodeMode::Cuboid);
    EXPECT_EQ(r.peaks, (std::vector<int>{91, 451, 631, 865}));
    EXPECT_NEAR(r.ratio.kappa, 1.3 / 1.5, 1e-12);
    ASSERT_EQ(r.corners.corners.size(), 4u);
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(r.corners.corners[k].x, gt.corners[k].x, 0.01) << k;
      EXPECT_NEAR(r.corners.corners[k].y_ceil, gt.corners[k].y_ceil, 0.01) << k;
      EXPECT_NEAR(r.corners.corners[k].y_floor, gt.corners[k].y_floor, 0.01) << k;
    }
    EXPECT_LT(max_vertex_error(r.metric_plan(box.h_c), box.plan), 1e-3);
    // walls: x = 2.8 / −1.2 (x_pp), z = 3.1 / −1.9 (y_pp = −z), in metres
    const double s = box.h_c / std::abs(r.ratio.z1);
    for (const auto& w : r.walls) {
      const double v = s * w.value;
      const double want = w.type == 0 ? (v > 0 ? 2.8 : -1.2) : (v > 0 ? 1.9 : -3.1);
      EXPECT_NEAR(v, want, 1e-3);
      EXPECT_NEAR(w.score, 1.0, 0.01);
    }
  }
}

// Boundary noise of up to ±1 row per column (uniform): the votes average it out — walls within
// 2 cm (per-column ranges are off by up to ~4 cm), corners within 0.5 px.
TEST(LayoutDecode, ManhattanBoxNoisyBoundaries) {
  const AnalyticRoom box = box_room();
  ColumnBoundaries b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int x = 0; x < W; ++x) {
    b.phi_ceil[x] += u(rng) * kPi / H;
    b.phi_floor[x] += u(rng) * kPi / H;
  }
  const CornerLayout gt = corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H);
  const std::vector<double> z = corner_logits(xs_of(gt));
  const LayoutDecodeResult r =
      decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H);
  ASSERT_TRUE(r.valid) << r.note;
  EXPECT_FALSE(r.cuboid);
  EXPECT_NEAR(r.ratio.kappa, 1.3 / 1.5, 0.01);
  EXPECT_LT(max_vertex_error(r.metric_plan(box.h_c), box.plan), 0.02);
  ASSERT_EQ(r.corners.corners.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(r.corners.corners[k].x, gt.corners[k].x, 0.5) << k;
}

// The manhattan path of the reference: decode, ray-cast the polygon, render D_b.
TEST(LayoutDecode, ManhattanBackgroundDepthBox) {
  const AnalyticRoom box = box_room();
  const ColumnBoundaries b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  const PrismDepth truth = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  const std::vector<double> z =
      corner_logits(xs_of(corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H)));
  BackgroundDepthInputs<double> in;
  in.width = W;
  in.height = H;
  in.phi_ceil = b.phi_ceil.data();
  in.phi_floor = b.phi_floor.data();
  in.corner_logit = z.data();
  in.depth = truth.depth.data();
  const auto m = compute_background_depth_manhattan(in);
  ASSERT_TRUE(m.used_polygon) << m.layout.note;
  EXPECT_TRUE(m.result.polygon_mode);
  EXPECT_NEAR(m.result.h_c, 1.5, 1e-9);
  double e = 0;
  for (size_t i = 0; i < truth.depth.size(); ++i)
    e = std::max(e, std::abs(m.result.background_depth[i] - truth.depth[i]));
  EXPECT_LT(e, 2e-3);  // walls within 1 mm, magnified at grazing angles
}

// L room. With HorizonNet's window (26 columns) the peaks of v5 (388.9) and v3 (399.2) merge and
// the decoder returns the camera's arm, [−4.4, 1.6] × [−1.3, 1.7], as HorizonNet does. With a
// small window the step wall is inferred through the occluding corner and all 6 vertices,
// the occluded v4 included, come back.
TEST(LayoutDecode, LRoomGeneral) {
  const AnalyticRoom l = l_room();
  const ColumnBoundaries b = render_boundaries(l.plan, l.h_c, l.h_u, W);
  // non-occluded corners only (v4 at 464.3 is hidden), as in the training target
  const std::vector<double> z = corner_logits({208.680402, 388.870846, 399.222781, 634.562885,
                                               878.700310});
  // HorizonNet's axis-aligned voting (the room is turned to its walls): the estimated yaw of the
  // default options is 0.2° off here, which moves the vertices by millimetres.
  LayoutDecodeOptions horizonnet;
  horizonnet.align_yaw = false;
  const LayoutDecodeResult arm =
      decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H, horizonnet);
  ASSERT_TRUE(arm.valid) << arm.note;
  EXPECT_EQ(arm.peaks.size(), 4u);
  EXPECT_LT(max_vertex_error(arm.metric_plan(l.h_c), {{-4.4, -1.3}, {-4.4, 1.7}, {1.6, 1.7}, {1.6, -1.3}}),
            1e-3);

  LayoutDecodeOptions opt = horizonnet;
  opt.peak_window_fraction = 0.01;  // r = 5 columns
  const LayoutDecodeResult r =
      decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H, opt);
  ASSERT_TRUE(r.valid) << r.note;
  EXPECT_FALSE(r.cuboid);
  EXPECT_EQ(r.peaks, (std::vector<int>{209, 389, 399, 635, 879}));
  ASSERT_EQ(r.walls.size(), 6u);
  int inferred = 0;
  for (const auto& w : r.walls) inferred += w.group < 0;
  EXPECT_EQ(inferred, 1);
  // The step runs along the ray between columns 399 and 400, 0.28 column from the true occluding
  // corner (399.22): ≈ 5 mm on v3 and v4, which no column sees.
  EXPECT_LT(max_vertex_error(r.metric_plan(l.h_c), l.plan), 0.01);
  const CornerLayout gt = corners_from_floor_plan(l.plan, l.h_c, l.h_u, W, H);
  ASSERT_EQ(r.corners.corners.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(r.corners.corners[k].x, gt.corners[k].x, 0.5) << k;
    EXPECT_NEAR(r.corners.corners[k].y_floor, gt.corners[k].y_floor, 0.5) << k;
  }
  // Every column's first hit on the decoded polygon is on the right wall, so the manhattan
  // background depth is exact, across the occlusion at column 399/400 included.
  const PrismDepth truth = render_room_depth(l.plan, l.h_c, l.h_u, W, H);
  BackgroundDepthInputs<double> in;
  in.width = W;
  in.height = H;
  in.phi_ceil = b.phi_ceil.data();
  in.phi_floor = b.phi_floor.data();
  in.corner_logit = z.data();
  in.depth = truth.depth.data();
  const auto m = compute_background_depth_manhattan(in, {}, opt);
  ASSERT_TRUE(m.used_polygon);
  double e = 0;
  for (size_t i = 0; i < truth.depth.size(); ++i)
    e = std::max(e, std::abs(m.result.background_depth[i] - truth.depth[i]));
  EXPECT_LT(e, 1e-6);
}

// align_yaw: the L room rotated by α about the camera (real photos are not turned to their walls
// as HorizonNet's pre-processing turns them). Exact boundaries and peaks at the visible corners:
// estimate_room_yaw finds α, and the decoding in the room's own axes recovers the six corners;
// without it the axis-aligned voting cannot fit the rotated walls.
TEST(LayoutDecode, AlignYawDecodesARotatedRoom) {
  const AnalyticRoom l = l_room();
  for (double deg : {0.0, 17.0, -31.0, 44.0}) {
    SCOPED_TRACE(deg);
    const double a = deg * M_PI / 180.0;
    FloorPlan plan;  // camera frame (x_c, z_c); the pp frame is (x_c, −z_c): rotate (x_c, z_c) by −α
    for (const auto& v : l.plan)
      plan.emplace_back(std::cos(a) * v.x() + std::sin(a) * v.y(), -std::sin(a) * v.x() + std::cos(a) * v.y());
    const ColumnBoundaries b = render_boundaries(plan, l.h_c, l.h_u, W);
    const CornerLayout gt = corners_from_floor_plan(plan, l.h_c, l.h_u, W, H);
    // The peaks: the non-occluded corners (a hidden one has a ceiling row that no column next to
    // it shows; the occluding one is seen from one side).
    std::vector<double> visible;
    for (const auto& c : gt.corners) {
      const int x = static_cast<int>(std::lround(c.x));
      double miss = 1e9;
      for (int o = -1; o <= 1; ++o)
        miss = std::min(miss, std::abs(H * (b.phi_ceil[((x + o) % W + W) % W] / M_PI + 0.5) - 0.5 - c.y_ceil));
      if (miss < 1.0) visible.push_back(c.x);
    }
    ASSERT_EQ(visible.size(), 5u);
    const std::vector<double> z = corner_logits(visible);

    std::vector<double> xp(W), yp(W);
    for (int x = 0; x < W; ++x) {
      const double c0 = 50.0 / std::tan(-b.phi_ceil[x]);
      xp[x] = c0 * std::sin(longitude(x, W));
      yp[x] = -c0 * std::cos(longitude(x, W));
    }
    const double est = estimate_room_yaw(xp, yp, W / 128);
    // α and α ± 90° are the same room axes; the estimate is reported in (−45°, 45°].
    const double want = std::remainder(a, M_PI / 2);
    EXPECT_NEAR(std::remainder(est - want, M_PI / 2), 0.0, 0.2 * M_PI / 180.0);

    LayoutDecodeOptions opt;
    opt.peak_window_fraction = 0.01;
    opt.align_yaw = true;
    const LayoutDecodeResult r = decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H, opt);
    ASSERT_TRUE(r.valid) << r.note;
    EXPECT_FALSE(r.cuboid);
    EXPECT_NEAR(r.yaw, est, 1e-12);
    EXPECT_EQ(r.corners.corners.size(), 6u);
    EXPECT_LT(max_vertex_error(r.metric_plan(l.h_c), plan), 0.03);
    if (deg != 0.0) {
      opt.align_yaw = false;
      const LayoutDecodeResult n = decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H, opt);
      EXPECT_EQ(n.yaw, 0.0);
      EXPECT_GT(n.valid ? max_vertex_error(n.metric_plan(l.h_c), plan) : 1e9, 0.2);
    }
  }
  // An axis-aligned boundary: α ≈ 0 (the chords that straddle a corner leave 0.014°); no usable
  // column (all NaN): 0.
  std::vector<double> xp(W), yp(W);
  const ColumnBoundaries b = render_boundaries(l.plan, l.h_c, l.h_u, W);
  for (int x = 0; x < W; ++x) {
    const double c0 = 50.0 / std::tan(-b.phi_ceil[x]);
    xp[x] = c0 * std::sin(longitude(x, W));
    yp[x] = -c0 * std::cos(longitude(x, W));
  }
  EXPECT_NEAR(estimate_room_yaw(xp, yp, W / 128), 0.0, 0.05 * M_PI / 180.0);
  const std::vector<double> nan(W, std::nan(""));
  EXPECT_EQ(estimate_room_yaw(nan, nan, 8), 0.0);
  EXPECT_THROW(estimate_room_yaw({1, 2}, {1, 2}, 1), pagc::Error);
}

TEST(LayoutDecode, PeaksWrapAndAsymmetricWindow) {
  std::vector<double> p(W, 0.01);
  // window 26 covers offsets −13 … +12
  p[100] = 0.9;
  p[113] = 0.95;  // +13 from 100: outside 100's window, so both are peaks
  p[300] = 0.9;
  p[287] = 0.95;  // −13 from 300: inside 300's window, 300 is suppressed
  p[1020] = 0.8;
  p[5] = 0.85;  // across the seam: 1020's window reaches column 8
  const auto peaks = find_corner_peaks(p, 26, 0.05);
  EXPECT_EQ(peaks, (std::vector<int>{5, 100, 113, 287}));
  EXPECT_EQ(find_corner_peaks(p, 26, 0.05, 2), (std::vector<int>{113, 287}));  // top 2, by x
  EXPECT_EQ(find_corner_peaks(p, 26, 0.88), (std::vector<int>{100, 113, 287}));
}

TEST(LayoutDecode, WallVote) {
  const std::vector<double> v = {5.1, 0.0, 5.0, 9.0, 0.1, 5.12, 0.2, 5.05};
  const WallVote a = vote_wall(v, 0.5, false);
  EXPECT_NEAR(a.value, (5.0 + 5.05 + 5.1 + 5.12) / 4, 1e-12);
  EXPECT_NEAR(a.score, 0.5, 1e-12);
  // no run of ≥ 40 %: median, score 0
  const WallVote b = vote_wall(v, 0.05, false);
  EXPECT_EQ(b.score, 0.0);
  EXPECT_NEAR(b.value, 0.5 * (5.0 + 5.05), 1e-12);
  // HorizonNet's quirk: a group with fewer values than tol votes the median
  const WallVote c = vote_wall(v, 10.0, true);
  EXPECT_EQ(c.score, 0.0);
  EXPECT_NEAR(c.value, 0.5 * (5.0 + 5.05), 1e-12);
}

// General mode with a single confident peak falls back to the cuboid (top-4 local maxima).
TEST(LayoutDecode, CuboidFallback) {
  const AnalyticRoom box = box_room();
  const ColumnBoundaries b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  const CornerLayout gt = corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H);
  std::vector<double> z = corner_logits(xs_of(gt), 0.04);  // every bump below min_v = 0.05
  z[91] = 3.0;
  const LayoutDecodeResult r =
      decode_manhattan_layout(z.data(), b.phi_ceil.data(), b.phi_floor.data(), W, H);
  ASSERT_TRUE(r.valid) << r.note;
  EXPECT_TRUE(r.cuboid);
  EXPECT_FALSE(r.note.empty());
  EXPECT_LT(max_vertex_error(r.metric_plan(box.h_c), box.plan), 1e-3);
}

TEST(LayoutDecode, UvJsonRoundTrip) {
  const AnalyticRoom l = l_room();
  const CornerLayout c = corners_from_floor_plan(l.plan, l.h_c, l.h_u, W, H);
  const nlohmann::json j = to_uv_json(c, 50.0, -50.0 * l.h_c / l.h_u);
  ASSERT_EQ(j["uv"].size(), 12u);
  EXPECT_NEAR(j["uv"][0][0].get<double>(), c.corners[0].x / W, 1e-15);
  EXPECT_LT(j["uv"][0][1].get<double>(), 0.5);  // ceiling point first
  EXPECT_GT(j["uv"][1][1].get<double>(), 0.5);
  const CornerLayout back = from_uv_json(nlohmann::json::parse(j.dump()), W, H);
  ASSERT_EQ(back.corners.size(), c.corners.size());
  for (size_t k = 0; k < c.corners.size(); ++k) {
    EXPECT_NEAR(back.corners[k].x, c.corners[k].x, 1e-9);
    EXPECT_NEAR(back.corners[k].y_floor, c.corners[k].y_floor, 1e-9);
  }
  const auto cor = to_cor_id(c);
  EXPECT_EQ(cor.size(), 12u);
  EXPECT_EQ(cor[2].x(), cor[3].x());
}

// A real HorizonNet output (its inference JSON, z0 = 50): every floor point must be the
// ceiling point's column pushed down to z1 with our row/latitude conventions.
TEST(LayoutDecode, HorizonNetDemoJsonConventions) {
  const char* shared = std::getenv("PAGC_SHARED_DIR");
  if (!shared) GTEST_SKIP() << "PAGC_SHARED_DIR not set: real-data check skipped";
  const std::filesystem::path p = std::filesystem::path(shared) / "data" /
                                  "panocontext_horizonnet_demo" /
                                  "demo_aligned_rgb.layout_pred_horizonnet.json";
  if (!std::filesystem::exists(p)) GTEST_SKIP() << p << " absent: real-data check skipped";
  std::ifstream f(p);
  const nlohmann::json j = nlohmann::json::parse(f);
  const CornerLayout c = from_uv_json(j, W, H);
  const double z0 = j["z0"].get<double>(), z1 = j["z1"].get<double>();
  ASSERT_EQ(c.corners.size(), 8u);
  for (const auto& k : c.corners) {
    const double rho = z0 / std::tan(-latitude(k.y_ceil, H));
    EXPECT_NEAR(row_of(std::atan(-z1 / rho), H), k.y_floor, 2e-3);  // float32 file
  }
  // Its floor plan is a simple polygon around the camera.
  const FloorPlan fp = floor_plan_from_corners(c, 1.6);
  EXPECT_TRUE(contains_origin(fp));
}
