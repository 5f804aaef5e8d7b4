// panorama/resample: edge-aware (joint bilateral + depth-similarity) upsampling of depth and the
// bilinear upsampling of smooth maps, on
//   - a synthetic wall edge (a depth step 2 m → 4 m with the photo's colour edge at the same
//     angle): no output value between the two depths anywhere, each pixel on its own side, while
//     plain bilinear does produce in-between values next to the edges (so the check can fail);
//   - a smooth field under a textured photo: error against the analytic field within 0.5 %;
//   - the seam: a field continuous across θ = ±π stays continuous (columns W−1 and 0);
//   - real rendered depth (synth/, exact per-pixel depth): a room rendered at 256×128
//     (the default model's size) upsampled to 512×256 against the same room rendered at
//     512×256, mean absolute error and RMSE at depth jumps and elsewhere against plain bilinear;
//   - invalid source depths and bad sizes;
// and the default model's 256×128 output upsampled to 2048×1024 stays in range (its timing is
// `pagc-bench upsample`).
// pagc-sanitize: host resampling
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>


#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "panorama/image_input.h"
#include "panorama/resample/bilinear_upsample.h"
#include "panorama/resample/edge_aware_upsample.h"
#include "panorama/resample/sample_grid.h"
#include "synth/synth_sample.h"

using namespace pagc;
using namespace pagc::resample;

namespace {

RgbImage solid(int w, int h) {
  RgbImage im;
  im.width = w;
  im.height = h;
  im.rgb.assign(size_t(w) * h * 3, 128);
  return im;
}

void set_pixel(RgbImage& im, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
  uint8_t* p = &im.rgb[(size_t(y) * im.width + x) * 3];
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

// A box-like scene in θ only: depth 4 m for source columns [20, 44), 2 m elsewhere; at the source
// size w the edges lie between columns 19|20 and 43|44, i.e. at θ = 2π·20/w − π and 2π·44/w − π.
constexpr int kSrcW = 64, kSrcH = 32, kOutW = 256, kOutH = 128;
bool far_side(double theta) { return theta >= 2 * geometry::kPi * 20 / kSrcW - geometry::kPi &&
                                     theta < 2 * geometry::kPi * 44 / kSrcW - geometry::kPi; }

struct StepScene {
  std::vector<float> depth;  // source
  RgbImage guide, guide_low;
};

StepScene step_scene() {
  StepScene s;
  s.depth.resize(size_t(kSrcW) * kSrcH);
  for (int y = 0; y < kSrcH; ++y)
    for (int x = 0; x < kSrcW; ++x) s.depth[size_t(y) * kSrcW + x] = far_side(geometry::longitude(x, kSrcW)) ? 4.0f : 2.0f;
  s.guide = solid(kOutW, kOutH);
  for (int y = 0; y < kOutH; ++y)
    for (int x = 0; x < kOutW; ++x) {
      const bool far = far_side(geometry::longitude(x, kOutW));
      set_pixel(s.guide, x, y, far ? 200 : 60, far ? 190 : 70, far ? 180 : 50);
    }
  s.guide_low = resize_area_rgb(s.guide, kSrcW, kSrcH);
  return s;
}

}  // namespace

TEST(ScaledGrid, PixelCentresMapToPixelCentres) {
  const SampleGrid g = scaled_grid(256, 128, 2048, 1024);
  // θ and φ of an output pixel equal those of its source position (exact in double, 1e-12).
  for (int x : {0, 1, 1023, 2047})
    EXPECT_NEAR(geometry::longitude(g.src_x[x], 256), geometry::longitude(x, 2048), 1e-12);
  for (int y : {0, 511, 512, 1023})
    EXPECT_NEAR(geometry::latitude(g.src_y[y], 128), geometry::latitude(y, 1024), 1e-12);
  EXPECT_THROW(scaled_grid(0, 128, 2048, 1024), Error);
}

TEST(EdgeAwareUpsample, WallEdgeHasNoInBetweenDepths) {
  const StepScene s = step_scene();
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  const std::vector<float> up = upsample_depth_edge_aware(s.depth, g, s.guide, s.guide_low);
  const std::vector<float> bl = upsample_bilinear(s.depth, g);
  ASSERT_EQ(up.size(), size_t(kOutW) * kOutH);
  int bilinear_between = 0;
  double worst = 0;
  for (int y = 0; y < kOutH; ++y)
    for (int x = 0; x < kOutW; ++x) {
      const float d = up[size_t(y) * kOutW + x];
      const float expected = far_side(geometry::longitude(x, kOutW)) ? 4.0f : 2.0f;
      worst = std::max(worst, double(std::abs(d - expected)));
      const float b = bl[size_t(y) * kOutW + x];
      if (b > 2.05f && b < 3.95f) ++bilinear_between;
    }
  // The other side's taps (ln 2 away) weigh e^−6 = 0.25 % of their bilinear weight, at most 7×
  // the own side's at 4× upsampling (weights 7/8 vs 1/8): a leak of ≤ 1.7 % of the 2 m jump,
  // 0.035 m; 0.05 m states "no value between the two depths" with that margin.
  EXPECT_LT(worst, 0.05) << "an output depth left its side of the wall edge";
  // Bilinear blurs each of the 2 edges over 4 output columns (one source pixel), every row.
  EXPECT_EQ(bilinear_between, 2 * 4 * kOutH);
  std::printf("[upsample] wall edge: edge-aware worst error %.2e m; bilinear in-between pixels %d\n", worst,
              bilinear_between);
}

TEST(EdgeAwareUpsample, WallEdgeWithoutColourEdgeStaysWithinOnePixelOfIt) {
  // A uniform photo gives no hint where the edge is: the depth term alone still keeps every value
  // at one of the two depths (no averaging), and the edge moves by at most one source pixel.
  const StepScene s = step_scene();
  const RgbImage flat = solid(kOutW, kOutH);
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  const std::vector<float> up = upsample_depth_edge_aware(s.depth, g, flat, resize_area_rgb(flat, kSrcW, kSrcH));
  int wrong_side = 0;
  for (int y = 0; y < kOutH; ++y)
    for (int x = 0; x < kOutW; ++x) {
      const float d = up[size_t(y) * kOutW + x];
      // 0.05 m: the leak bound of the test above.
      ASSERT_TRUE(std::abs(d - 2.0f) < 0.05f || std::abs(d - 4.0f) < 0.05f) << "in-between depth " << d << " at " << x;
      const float expected = far_side(geometry::longitude(x, kOutW)) ? 4.0f : 2.0f;
      if (std::abs(d - expected) > 0.05f) ++wrong_side;
    }
  // The nearest source pixel decides: every output pixel lies within half a source pixel of its
  // own side's nearest source centre, so none is on the wrong side.
  EXPECT_EQ(wrong_side, 0);
}

// A smooth field continuous across the seam: D = 2.5 + 0.5 cos θ + 0.3 sin(2φ) + 0.2 sin θ.
double smooth_field(double theta, double phi) { return 2.5 + 0.5 * std::cos(theta) + 0.2 * std::sin(theta) + 0.3 * std::sin(2 * phi); }

TEST(EdgeAwareUpsample, SmoothFieldUnderTexturedPhotoAndSeam) {
  std::vector<float> depth(size_t(kSrcW) * kSrcH);
  for (int y = 0; y < kSrcH; ++y)
    for (int x = 0; x < kSrcW; ++x)
      depth[size_t(y) * kSrcW + x] =
          static_cast<float>(smooth_field(geometry::longitude(x, kSrcW), geometry::latitude(y, kSrcH)));
  RgbImage textured = solid(kOutW, kOutH);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(90, 170);  // strong texture: ±40 levels, 3σ_c
  for (auto& v : textured.rgb) v = static_cast<uint8_t>(level(rng));
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  const std::vector<float> up = upsample_depth_edge_aware(depth, g, textured, resize_area_rgb(textured, kSrcW, kSrcH));
  const std::vector<float> bl = upsample_bilinear(depth, g);
  double worst_rel = 0, worst_vs_bilinear = 0;
  for (int y = 0; y < kOutH; ++y)
    for (int x = 0; x < kOutW; ++x) {
      const double truth = smooth_field(geometry::longitude(x, kOutW), geometry::latitude(y, kOutH));
      const size_t i = size_t(y) * kOutW + x;
      worst_rel = std::max(worst_rel, std::abs(up[i] - truth) / truth);
      worst_vs_bilinear = std::max(worst_vs_bilinear, double(std::abs(up[i] - bl[i])) / truth);
    }
  // On a smooth surface the result is bilinear whatever the texture: the field changes by
  // ≤ 0.6 m/rad · 0.1 rad ≈ 2.5 % per source pixel, so the depth term weighs every tap ≥ 0.99 and
  // moves the value by < 1 % of a pixel's change: 0.03 %, asserted 0.1 %.
  EXPECT_LT(worst_vs_bilinear, 0.001);
  // Against the field itself: bilinear's h²/8·|D''| ≈ 0.1 %, but the outermost output rows lie
  // beyond the first/last source row centre and take its value (rows clamp): 0.3·Δsin 2φ ≈ 0.022 m
  // of ~2 m there, 1.1 %. 1.5 % bounds it.
  EXPECT_LT(worst_rel, 0.015);
  // Seam: with a flat photo, the jump between columns W−1 and 0 is no bigger than between any two
  // neighbouring columns (1e-6 m slack for float rounding).
  const RgbImage flat = solid(kOutW, kOutH);
  const std::vector<float> f = upsample_depth_edge_aware(depth, g, flat, resize_area_rgb(flat, kSrcW, kSrcH));
  for (int y = 0; y < kOutH; y += 9) {
    const float* row = &f[size_t(y) * kOutW];
    double interior = 0;
    for (int x = 1; x < kOutW; ++x) interior = std::max(interior, double(std::abs(row[x] - row[x - 1])));
    EXPECT_LE(std::abs(row[0] - row[kOutW - 1]), interior + 1e-6) << "row " << y;
    // And the seam values are the field's (the wrap is real, not a clamp): 1.5 % as above.
    const double truth = smooth_field(geometry::longitude(0, kOutW), geometry::latitude(y, kOutH));
    EXPECT_NEAR(row[0], truth, 0.015 * truth);
  }
  std::printf("[upsample] smooth field under texture: worst relative error %.4f, vs bilinear %.2e\n", worst_rel,
              worst_vs_bilinear);
}

TEST(EdgeAwareUpsample, InvalidSourceDepthsTakeNoPart) {
  std::vector<float> depth(size_t(kSrcW) * kSrcH, 3.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  depth[5 * kSrcW + 5] = nan;
  depth[5 * kSrcW + 6] = 0.0f;
  depth[5 * kSrcW + 7] = -1.0f;
  const RgbImage flat = solid(kOutW, kOutH);
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  const std::vector<float> up = upsample_depth_edge_aware(depth, g, flat, resize_area_rgb(flat, kSrcW, kSrcH));
  // Every output pixel has valid taps: exactly 3 m everywhere (a weighted mean of 3s; 1e-6).
  for (float v : up) ASSERT_NEAR(v, 3.0f, 1e-6f);
  // No valid tap at all: NaN.
  const std::vector<float> none(size_t(kSrcW) * kSrcH, nan);
  for (float v : upsample_depth_edge_aware(none, g, flat, resize_area_rgb(flat, kSrcW, kSrcH)))
    ASSERT_TRUE(std::isnan(v));
}

TEST(EdgeAwareUpsample, BadSizesAreErrors) {
  const StepScene s = step_scene();
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  std::vector<float> short_depth(10, 1.0f);
  EXPECT_THROW(upsample_depth_edge_aware(short_depth, g, s.guide, s.guide_low), Error);
  EXPECT_THROW(upsample_depth_edge_aware(s.depth, g, s.guide_low, s.guide_low), Error);
  EXPECT_THROW(upsample_depth_edge_aware(s.depth, g, s.guide, s.guide), Error);
  EdgeAwareOptions bad;
  bad.sigma_depth = 0;
  EXPECT_THROW(upsample_depth_edge_aware(s.depth, g, s.guide, s.guide_low, bad), Error);
  bad = {};
  bad.sigma_colour = -1;
  EXPECT_THROW(upsample_depth_edge_aware(s.depth, g, s.guide, s.guide_low, bad), Error);
  EXPECT_THROW(upsample_bilinear(short_depth, g), Error);
}

TEST(BilinearUpsample, PeriodicInXClampedInY) {
  // v = column index of the source: across the seam, output column 0 (source x = −0.375) lies
  // between source columns 63 and 0 and gets 0.375·63 + 0.625·0; rows beyond the border clamp.
  std::vector<float> v(size_t(kSrcW) * kSrcH);
  for (int y = 0; y < kSrcH; ++y)
    for (int x = 0; x < kSrcW; ++x) v[size_t(y) * kSrcW + x] = float(x) + 1000.0f * y;
  const SampleGrid g = scaled_grid(kSrcW, kSrcH, kOutW, kOutH);
  const std::vector<float> o = upsample_bilinear(v, g);
  EXPECT_NEAR(o[0], 0.375f * 63.0f, 1e-4f);          // row 0 clamps to source row 0
  EXPECT_NEAR(o[5], 0.875f, 1e-4f);                  // x = 5 → source 0.875
  EXPECT_NEAR(o[size_t(kOutH - 1) * kOutW + 5], 0.875f + 1000.0f * (kSrcH - 1), 1e-2f);
}

// Real rendered depth: the same room at the model's size and at twice it.
TEST(EdgeAwareUpsample, BeatsBilinearAtDepthJumpsOnRenderedRooms) {
  struct Err {
    double se = 0, ae = 0;
    void add(double e) { se += e * e; ae += std::abs(e); }
  };
  Err edge_up, edge_bl, far_up, far_bl;
  long n_edge = 0, n_far = 0;
  for (uint64_t seed : {3u, 11u, 29u}) {
    synth::RenderOptions lo, hi;
    lo.width = 256;
    lo.height = 128;
    hi.width = 512;
    hi.height = 256;
    // No simulated camera: its noise and JPEG would differ between the two sizes.
    const synth::CameraOptions none{synth::CameraMode::None};
    const synth::SynthSample a = synth::make_synth_sample(seed, lo, {}, none);
    const synth::SynthSample b = synth::make_synth_sample(seed, hi, {}, none);
    const std::vector<float> depth_lo(a.image.depth.begin(), a.image.depth.end());
    const SampleGrid g = scaled_grid(256, 128, 512, 256);
    const std::vector<float> up =
        upsample_depth_edge_aware(depth_lo, g, b.image.rgb, resize_area_rgb(b.image.rgb, 256, 128));
    const std::vector<float> bl = upsample_bilinear(depth_lo, g);
    const auto& gt = b.image.depth;
    const auto at = [&](int yy, int xx) { return gt[size_t(std::clamp(yy, 0, 255)) * 512 + geometry::wrap_column(xx, 512)]; };
    const auto jump = [](double p, double q) { return std::max(p, q) > 1.25 * std::min(p, q); };
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 512; ++x) {
        // Near a depth jump: two neighbouring GT pixels 25 % apart within 2 pixels (a step, not a
        // ramp: smooth surfaces change by well under 25 % per pixel at 512×256).
        bool near_jump = false;
        for (int dy = -2; dy <= 2 && !near_jump; ++dy)
          for (int dx = -2; dx <= 2 && !near_jump; ++dx)
            near_jump = jump(at(y + dy, x + dx), at(y + dy, x + dx + 1)) || jump(at(y + dy, x + dx), at(y + dy + 1, x + dx));
        const size_t i = size_t(y) * 512 + x;
        if (near_jump) {
          edge_up.add(up[i] - gt[i]);
          edge_bl.add(bl[i] - gt[i]);
          ++n_edge;
        } else {
          far_up.add(up[i] - gt[i]);
          far_bl.add(bl[i] - gt[i]);
          ++n_far;
        }
      }
  }
  const auto rmse = [](const Err& e, long n) { return std::sqrt(e.se / n); };
  std::printf("[upsample] rendered rooms 256x128 -> 512x256, %ld pixels near jumps / %ld others:\n"
              "[upsample]   near jumps: MAE edge-aware %.4f m vs bilinear %.4f m, RMSE %.4f vs %.4f m\n"
              "[upsample]   elsewhere:  MAE %.4f vs %.4f m, RMSE %.4f vs %.4f m\n",
              n_edge, n_far, edge_up.ae / n_edge, edge_bl.ae / n_edge, rmse(edge_up, n_edge), rmse(edge_bl, n_edge),
              far_up.ae / n_far, far_bl.ae / n_far, rmse(far_up, n_far), rmse(far_bl, n_far));
  ASSERT_GT(n_edge, 2000);  // the rooms have jumps to test on (furniture, openings, occluding walls)
  // At jumps the low-res grid cannot place a step better than a source pixel: where the photo
  // tells the side, edge-aware is right and sharp, where it guesses wrong it errs by the whole
  // jump, while bilinear always errs by about half of it. So the mean error must drop clearly
  // (measured −37 %; asserted −20 %) and the RMSE, dominated by the wrong guesses, must not grow
  // (measured −3 %; asserted ≤ +2 %).
  EXPECT_LT(edge_up.ae / n_edge, 0.8 * edge_bl.ae / n_edge);
  EXPECT_LT(rmse(edge_up, n_edge), 1.02 * rmse(edge_bl, n_edge));
  // Away from jumps it is bilinear up to the depth term on steep ramps: RMSE within 5 % + 0.5 mm.
  EXPECT_LT(rmse(far_up, n_far), 1.05 * rmse(far_bl, n_far) + 5e-4);
}

// The default model's size to a 2048×1024 photo: every output is a weighted mean of positive
// weights, so it stays within the room's depth range (no overshoot). Its time is measured by
// `pagc-bench upsample` (docs/PERFORMANCE.md), not here.
TEST(EdgeAwareUpsample, DefaultModelSizeTo2048StaysInRange) {
  synth::RenderOptions lo;
  lo.width = 256;
  lo.height = 128;
  const synth::SynthSample a = synth::make_synth_sample(5, lo, {}, synth::CameraOptions{synth::CameraMode::None});
  const std::vector<float> depth(a.image.depth.begin(), a.image.depth.end());
  const RgbImage guide = resize_rgb(a.image.rgb, 2048, 1024);  // a 2048×1024 photo of the room
  const SampleGrid g = scaled_grid(256, 128, 2048, 1024);
  const std::vector<float> up = upsample_depth_edge_aware(depth, g, guide, resize_area_rgb(guide, 256, 128));
  ASSERT_EQ(up.size(), size_t(2048) * 1024);
  const auto [mn, mx] = std::minmax_element(depth.begin(), depth.end());
  for (float v : up) ASSERT_TRUE(v >= *mn - 1e-5f && v <= *mx + 1e-5f);
}
