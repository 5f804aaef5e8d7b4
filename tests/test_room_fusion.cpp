// PA-BDR + FMG + fusion wired into the inference (network/room_fusion.h): the tiny golden
// model run end to end in raw and manhattan mode, its D_b / w / D_f / h_c / h_u against the CPU
// double reference (panorama/geometry/background_depth_ref.h) computed from the same run's
// D_p, logits, layout and pose.
// pagc-portability: the GPU geometry stage, on every device configuration
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "panorama/geometry/background_depth_ref.h"
#include "api/model_input.h"
#include "panorama/image_input.h"
#include "network/pagcnet_runtime.h"
#include "test_support.h"

using namespace pagc;
using namespace pagc::geometry;

namespace {

// Same tolerances as the kernels' own test (test_background_depth_gpu.cpp, T2).
constexpr double kScalarRel = 4e-6, kDepthRel = 1e-5, kWeightAbs = 2e-6;

NetworkOutputs run_tiny(FusionMode mode, const BackgroundDepthOptions& bo = {}) {
  const std::string dir = test::source_dir() + "/tests/data/golden_tiny";
  auto model = PagcnetRuntime::from_file(test::context(), dir + "/weights.safetensors");
  ModelOptions o;
  o.fusion_options.mode = mode;
  o.fusion_options.background = bo;
  model->prepare(0, o);
  return model->run(normalise_rgb(load_panorama(dir + "/image.png"), model->config().input_norm));
}

BackgroundDepthInputs<float> reference_inputs(const NetworkOutputs& o) {
  BackgroundDepthInputs<float> in;
  in.width = o.W;
  in.height = o.H;
  in.corner_logit = o.layout.data();
  in.phi_ceil = o.layout.data() + o.W;
  in.phi_floor = o.layout.data() + 2 * o.W;
  in.depth = o.depth.data();
  in.z_bg = o.seg_bg.data();
  in.z_ir = o.seg_ir.data();
  in.h_pose = o.pose[0];
  in.h_u_pose = o.pose[1];
  return in;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-30); }

// Every pixel: D_b relative, w absolute, D_f within what w's and D_b's errors allow.
void expect_pixels(const Result& g, const BackgroundDepthResult& r, const std::vector<float>& dp) {
  size_t bad = 0, valid = 0;
  double worst_db = 0, worst_w = 0;
  for (size_t i = 0; i < dp.size(); ++i) {
    const bool rv = r.background_valid[i] != 0;
    valid += rv;
    if ((g.background_valid[i] != 0) != rv) {
      ++bad;
      continue;
    }
    const double e_db = rel(g.background_depth[i], r.background_depth[i]);
    const double e_w = std::abs(g.fusion_weight[i] - r.weight[i]);
    const double df_tol = kWeightAbs * std::abs(r.background_depth[i] - dp[i]) +
                          kDepthRel * std::abs(r.fused_depth[i]) + 1e-6 * std::abs(dp[i]) + 1e-12;
    worst_db = std::max(worst_db, e_db);
    worst_w = std::max(worst_w, e_w);
    if (!(e_db <= kDepthRel && e_w <= kWeightAbs && std::abs(g.fused_depth[i] - r.fused_depth[i]) <= df_tol)) ++bad;
  }
  std::printf("  valid D_b pixels %zu of %zu, worst D_b rel %.3g, worst w abs %.3g\n", valid, dp.size(),
              worst_db, worst_w);
  EXPECT_EQ(bad, 0u);
}

void expect_scalars(const BackgroundDepthScalars& s, const BackgroundDepthResult& r) {
  EXPECT_EQ(s.valid_columns, r.valid_columns);
  EXPECT_EQ(s.height_source, r.height_source);
  EXPECT_EQ(s.ceiling_source, r.ceiling_source);
  EXPECT_EQ(s.layout_valid, r.layout_valid);
  if (std::isfinite(r.h_c)) EXPECT_LE(rel(s.h_c, r.h_c), kScalarRel);
  else EXPECT_FALSE(std::isfinite(s.h_c));
  if (std::isfinite(r.h_u)) EXPECT_LE(rel(s.h_u, r.h_u), kScalarRel);
  else EXPECT_FALSE(std::isfinite(s.h_u));
  ASSERT_EQ(s.h_geo.has_value(), r.h_geo.has_value());
  if (r.h_geo) EXPECT_LE(rel(*s.h_geo, *r.h_geo), kScalarRel);
  std::printf("  h_c %.6f (pose %.6f, geo %s, %d columns), h_u %.6f\n", s.h_c, s.h_pose.value_or(NAN),
              s.h_geo ? std::to_string(*s.h_geo).c_str() : "none", s.valid_columns, s.h_u);
}

}  // namespace

TEST(RoomFusion, RawModeMatchesCpuReferenceOnTheNetworksOwnOutputs) {
  const NetworkOutputs o = run_tiny(FusionMode::Raw);
  ASSERT_TRUE(o.fusion.has_value());
  ASSERT_TRUE(o.room.has_value());
  const Result& g = *o.fusion;
  ASSERT_EQ(g.fused_depth.size(), o.depth.size());
  EXPECT_FALSE(o.room->polygon_mode);
  const BackgroundDepthResult r = compute_background_depth(reference_inputs(o));
  expect_scalars(*o.room, r);
  // The Result the stage filled carries the scalars it read.
  EXPECT_EQ(g.camera_height, o.room->h_c);
  EXPECT_EQ(g.ceiling_distance, o.room->h_u);
  EXPECT_EQ(g.columns_used, o.room->valid_columns);
  ASSERT_TRUE(g.layout.has_value());
  EXPECT_EQ(g.layout->phi_floor, std::vector<float>(o.layout.begin() + 2 * o.W, o.layout.end()));
  expect_pixels(g, r, o.depth);
  // The fused depth is what the outputs hand out.
  EXPECT_EQ(&o.fused_depth(), &g.fused_depth);
}

TEST(RoomFusion, OptionsReachTheKernels) {
  // Fewer columns needed (so h_geo exists and is fused with ĥ_c) and RGCNet's w_max of 0.5.
  BackgroundDepthOptions bo;
  bo.min_valid_columns = 1;
  bo.w_max = 0.5;
  const NetworkOutputs o = run_tiny(FusionMode::Raw, bo);
  ASSERT_TRUE(o.fusion.has_value());
  const BackgroundDepthResult r = compute_background_depth(reference_inputs(o), bo);
  ASSERT_TRUE(o.room.has_value());
  expect_scalars(*o.room, r);
  expect_pixels(*o.fusion, r, o.depth);
  for (float w : o.fusion->fusion_weight) ASSERT_LE(w, 0.5f);
}

TEST(RoomFusion, ManhattanModeMatchesCpuReference) {
  const NetworkOutputs o = run_tiny(FusionMode::Manhattan);
  ASSERT_TRUE(o.fusion.has_value());
  const ManhattanBackgroundDepth m = compute_background_depth_manhattan(reference_inputs(o));
  ASSERT_TRUE(o.room.has_value());
  EXPECT_EQ(o.fusion->used_polygon, m.used_polygon);
  EXPECT_EQ(o.room->polygon_mode, m.used_polygon);
  ASSERT_TRUE(o.fusion->layout.has_value());
  EXPECT_EQ(o.fusion->layout->decoded.peaks, m.layout.peaks);
  EXPECT_EQ(o.fusion->layout->decoded.valid, m.layout.valid);
  std::printf("  polygon %s, %zu corners, %zu peaks%s%s\n", m.used_polygon ? "valid" : "invalid (raw fallback)",
              m.layout.corners.corners.size(), m.layout.peaks.size(), m.layout.note.empty() ? "" : ": ",
              m.layout.note.c_str());
  expect_scalars(*o.room, m.result);
  expect_pixels(*o.fusion, m.result, o.depth);
}

TEST(RoomFusion, FusionOffLeavesThePredictedDepth) {
  const std::string dir = test::source_dir() + "/tests/data/golden_tiny";
  auto model = PagcnetRuntime::from_file(test::context(), dir + "/weights.safetensors");
  ModelOptions opt;
  opt.fusion = false;
  model->prepare(0, opt);
  const NetworkOutputs o = model->run(normalise_rgb(load_panorama(dir + "/image.png"), model->config().input_norm));
  EXPECT_FALSE(o.fusion.has_value());
  EXPECT_FALSE(o.room.has_value());
  EXPECT_EQ(&o.fused_depth(), &o.depth);
}

TEST(RoomFusion, LayoutOnlyModelFallsBackWithoutRegionAndPose) {
  // The tiny config with the layout decoder alone (seeded weights): σ(z_bg) = 1, nothing
  // irregular, h_c from the geometry alone (docs/spec/GEOMETRY.md fallbacks), same as the reference.
  const std::string dir = test::source_dir() + "/tests/data/golden_tiny";
  ModelConfig cfg = PagcnetRuntime::from_file(test::context(), dir + "/weights.safetensors")->config();
  cfg.decoders.region = false;
  cfg.decoders.pose = false;
  auto model = PagcnetRuntime::seeded(test::context(), cfg, 7);
  BackgroundDepthOptions bo;
  bo.min_valid_columns = 1;
  ModelOptions o;
  o.fusion_options.background = bo;
  model->prepare(0, o);
  const NetworkOutputs out = model->run(normalise_rgb(load_panorama(dir + "/image.png"), cfg.input_norm));
  ASSERT_TRUE(out.fusion.has_value());
  ASSERT_TRUE(out.room.has_value());
  ASSERT_FALSE(out.has_pose);
  ASSERT_TRUE(out.seg_bg.empty());
  BackgroundDepthInputs<float> in;
  in.width = out.W;
  in.height = out.H;
  in.corner_logit = out.layout.data();
  in.phi_ceil = out.layout.data() + out.W;
  in.phi_floor = out.layout.data() + 2 * out.W;
  in.depth = out.depth.data();
  const BackgroundDepthResult r = compute_background_depth(in, bo);
  EXPECT_NE(r.height_source, HeightSource::Fused);
  EXPECT_NE(r.height_source, HeightSource::PoseOnly);
  expect_scalars(*out.room, r);
  expect_pixels(*out.fusion, r, out.depth);
}
