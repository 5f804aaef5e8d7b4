// fp16 storage on a device whose RGBA16F format cannot back a uniform texel buffer
// (DeviceCaps::fp16_texel_buffers false): Context::pipeline then maps every fp16 pipeline that
// reads texel buffers to its .storage.fp16 build (docs/PORTABILITY.md). lavapipe has the format,
// so the test turns the capability off through ContextOptions::adjust_caps and checks that
//   - the pipelines really are the storage builds (no texel binding left),
//   - every node of the tiny golden model still matches its CPU reference in check mode (the
//     fp16 tolerance of network/node_check.h), so every op the network uses runs that fallback,
//   - the outputs equal those of the texel-read fp16 builds (the same half values reach the same
//     fp32 arithmetic: rel L2 ≤ 1e-6 per output; 0 on lavapipe, where the two builds compile to
//     the same arithmetic, but another compiler may contract them differently).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "api/model_input.h"
#include "engine/context.h"
#include "engine/pipeline.h"
#include "engine/shader_registry.h"
#include "network/check_run.h"
#include "network/pagcnet_runtime.h"
#include "panorama/image_input.h"
#include "test_support.h"

using namespace pagc;

namespace {

constexpr double kSameBuildRel = 1e-6;

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }

std::unique_ptr<Context> fp16_context(bool texel_buffers) {
  ContextOptions o;
  o.quiet = true;
  o.precision = "fp16";
  if (!texel_buffers) o.adjust_caps = [](DeviceCaps& c) { c.fp16_texel_buffers = false; };
  return std::make_unique<Context>(o);
}

bool has_fp16_storage() {
  return test::context().caps().storage_16bit;
}

NetworkOutputs run_tiny(Context& ctx, CheckReport* report) {
  auto model = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
  model->prepare(0, ModelOptions{});
  const std::vector<float> input =
      normalise_rgb(load_panorama(tiny_dir() + "/image.png"), model->config().input_norm);
  if (!report) return model->run(input);
  CheckOptions all;
  all.stop_at_first_failure = false;
  NetworkOutputs out;
  *report = model->run_checked(input, all, &out);
  return out;
}

void expect_same(const char* what, const std::vector<float>& storage, const std::vector<float>& texel) {
  ASSERT_FALSE(texel.empty()) << what;
  ASSERT_EQ(storage.size(), texel.size()) << what;
  const double e = test::rel_l2(storage, texel);
  std::printf("  %-16s rel L2 %.3g against the texel-read build\n", what, e);
  EXPECT_LE(e, kSameBuildRel) << what;
}

// LayerNorm's row-per-lane kernel as ops/layer_norm.cpp describes it: input as a texel buffer.
PipelineDesc layer_norm_desc() {
  PipelineDesc desc;
  desc.shader = ShaderId::layer_norm;
  desc.push_size = 8;
  desc.constant(0, 32u).constant_f(1, 1e-5f).constant(2, 0u);
  desc.bindings = {BindKind::UniformTexel, BindKind::Storage, BindKind::Storage, BindKind::Storage};
  return desc;
}

}  // namespace

TEST(Fp16StorageReads, PipelinesAreTheStorageBuilds) {
  if (!has_fp16_storage()) GTEST_SKIP() << "the device has no storageBuffer16BitAccess: no fp16 storage to test";
  auto storage_ctx = fp16_context(false);
  ASSERT_FALSE(storage_ctx->caps().fp16_texel_buffers);
  ASSERT_EQ(storage_ctx->storage_type(), StorageType::F16);
  const Pipeline& s = storage_ctx->pipeline(layer_norm_desc());
  EXPECT_EQ(s.desc.shader, ShaderId::layer_norm_storage_fp16) << s.desc.shader_name();
  EXPECT_EQ(s.desc.bindings[0], BindKind::Storage);

  auto texel_ctx = fp16_context(true);
  if (!texel_ctx->caps().fp16_texel_buffers)
    GTEST_SKIP() << "the device has no RGBA16F uniform texel buffers: no texel-read build to compare with";
  const Pipeline& t = texel_ctx->pipeline(layer_norm_desc());
  EXPECT_EQ(t.desc.shader, ShaderId::layer_norm_fp16) << t.desc.shader_name();
  EXPECT_EQ(t.desc.bindings[0], BindKind::UniformTexel);
}

TEST(Fp16StorageReads, TinyModelEveryNodeMatchesItsReferenceAndTheTexelBuild) {
  if (!has_fp16_storage()) GTEST_SKIP() << "the device has no storageBuffer16BitAccess: no fp16 storage to test";
  auto storage_ctx = fp16_context(false);
  ASSERT_EQ(storage_ctx->storage_type(), StorageType::F16);
  ASSERT_FALSE(storage_ctx->caps().fp16_texel_buffers);
  CheckReport report;
  const NetworkOutputs s = run_tiny(*storage_ctx, &report);
  std::printf("%s\n", report.summary().c_str());
  ASSERT_GT(report.graph_nodes, 0u);
  EXPECT_TRUE(report.unchecked.empty());
  EXPECT_EQ(report.failed, 0u) << report.failure_message();
  EXPECT_EQ(report.passed, report.graph_nodes);
  for (const NodeCheckResult& n : report.nodes) EXPECT_LE(n.rel_l2, n.tolerance) << n.name;
  // What ran: fp16 builds only, no texel binding, and storage builds among them (on lavapipe
  // LayerNorm, PanoSA and the GEMMs read their inputs as texels otherwise).
  size_t storage_builds = 0;
  for (const Pipeline* p : storage_ctx->pipelines()) {
    const std::string name = p->desc.shader_name();
    for (BindKind b : p->desc.bindings) EXPECT_NE(b, BindKind::UniformTexel) << name;
    if (name.find(".storage.fp16") != std::string::npos) ++storage_builds;
  }
  std::printf("  %zu pipelines, %zu of them .storage.fp16 builds\n", storage_ctx->pipelines().size(), storage_builds);
  EXPECT_GT(storage_builds, 0u);

  auto texel_ctx = fp16_context(true);
  if (!texel_ctx->caps().fp16_texel_buffers)
    GTEST_SKIP() << "the device has no RGBA16F uniform texel buffers: no texel-read build to compare with";
  const NetworkOutputs t = run_tiny(*texel_ctx, nullptr);
  expect_same("depth", s.depth, t.depth);
  expect_same("seg_bg", s.seg_bg, t.seg_bg);
  expect_same("layout", s.layout, t.layout);
  ASSERT_TRUE(s.fusion && t.fusion);
  expect_same("fused_depth", s.fusion->fused_depth, t.fusion->fused_depth);
  ASSERT_TRUE(s.has_pose && t.has_pose);
  EXPECT_NEAR(s.pose[0], t.pose[0], 1e-6 * std::abs(t.pose[0]));
}
