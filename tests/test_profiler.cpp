// Per-dispatch timestamps and the Chrome trace: one event per dispatch, valid JSON; pipeline
// statistics against each dispatch's declared invocations.
// pagc-portability: pipeline statistics are optional (SwiftShader has none); the check must say so
// pagc-sanitize: engine host code
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/pipeline_executable_stats.h"
#include "engine/profile_report.h"
#include "engine/shader_registry.h"
#include "engine/spirv_local_size.h"
#include "ops/elementwise.h"
#include "ops/gemm.h"
#include "device_tensor.h"
#include "test_support.h"

using namespace pagc;

TEST(Profiler, TraceHasOneEventPerDispatchWithTimes) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  const int n = 256;
  auto x = test::upload({n, 32}, test::random_vector(n * 32, 1));
  auto w = test::upload({32, 32}, test::random_vector(32 * 32, 2));
  auto b = test::upload({32}, test::random_vector(32, 3));
  auto y = test::nan_output({n, 32});
  ops::Gemm::Params gp;
  gp.M = n;
  gp.N = 32;
  gp.K = 32;
  ops::Gemm gemm(ctx, gp);
  ops::Elementwise gelu(ctx, {ops::Elementwise::Kind::Unary, ops::Activation::Gelu});
  Recording rec(ctx, {true});
  gemm.record(rec, x, w, b.ptr(), nullptr, y, "block0.fc1");
  gelu.record(rec, y, y, y, "block0.act");
  gemm.record(rec, y, w, b.ptr(), nullptr, x, "block0.fc2");
  rec.submit();
  ASSERT_EQ(rec.records().size(), 3u);
  for (const auto& r : rec.records()) {
    EXPECT_GE(r.gpu_ms, 0.0);
    EXPECT_LT(r.gpu_ms, 10000.0);
    EXPECT_GE(r.start_ms, 0.0);
  }
  EXPECT_EQ(rec.records()[0].flops, 2ull * n * 32 * 32);
  EXPECT_EQ(rec.records()[0].stage, "block0.fc1");

  auto path = std::filesystem::temp_directory_path() / ("pagc_trace_" + std::to_string(::getpid()) + ".json");
  write_chrome_trace(path.string(), rec.records(), ctx.caps().name);
  std::ifstream f(path);
  auto doc = nlohmann::json::parse(f);
  ASSERT_TRUE(doc.contains("traceEvents"));
  std::map<std::string, std::vector<nlohmann::json>> by_phase;
  for (const auto& e : doc["traceEvents"]) by_phase[e.at("ph").get<std::string>()].push_back(e);
  const auto& slices = by_phase["X"];
  ASSERT_EQ(slices.size(), 3u);
  EXPECT_EQ(doc["traceEvents"][0]["name"], "gemm");  // the dispatches come first, in recording order
  EXPECT_EQ(slices[1]["cat"], "block0.act");
  // Events are in submission order on one timeline: the stage "block0" is one track.
  EXPECT_LE(slices[0]["ts"].get<double>(), slices[2]["ts"].get<double>());
  EXPECT_EQ(slices[0]["tid"], slices[2]["tid"]);
  ASSERT_EQ(by_phase["M"].size(), 2u);  // the track's name and sort index
  EXPECT_EQ(by_phase["M"][0]["args"]["name"], "block0");
  // gelu reads what fc1 wrote, fc2 what gelu wrote: a barrier before each, as instant events.
  ASSERT_EQ(by_phase["i"].size(), 2u);
  EXPECT_EQ(by_phase["i"][0]["name"], "barrier");
  EXPECT_EQ(by_phase["i"][0]["ts"], slices[1]["ts"]);
  EXPECT_EQ(by_phase["i"][1]["args"]["before"], 2);
  // Two counters per dispatch, at its start and back to 0 at its end.
  ASSERT_EQ(by_phase["C"].size(), 12u);
  const double gflops = by_phase["C"][0]["args"]["GFLOP/s"].get<double>();
  EXPECT_NEAR(gflops, rec.records()[0].flops / (rec.records()[0].gpu_ms * 1e6), 1e-9 * (1 + gflops));
  EXPECT_EQ(by_phase["C"][2]["args"]["GFLOP/s"], 0);
  EXPECT_FALSE(doc["otherData"].contains("profile"));  // none given
  std::filesystem::remove(path);
  const auto with_profile = nlohmann::json::parse(chrome_trace_json(rec.records(), "d", {{"format", "pagc-profile"}}));
  EXPECT_EQ(with_profile["otherData"]["profile"]["format"], "pagc-profile");

  auto by_op = group_records(rec.records(), GroupBy::Op);
  ASSERT_EQ(by_op.size(), 2u);
  auto by_top = group_records(rec.records(), GroupBy::TopStage);
  ASSERT_EQ(by_top.size(), 1u);
  EXPECT_EQ(by_top[0].name, "block0");
  EXPECT_EQ(by_top[0].dispatches, 3);
}

TEST(Profiler, OffByDefaultRecordsNoTimes) {
  auto& ctx = test::context();
  auto x = test::upload({16}, std::vector<float>(16, 1.0f));
  ops::Elementwise op(ctx, {ops::Elementwise::Kind::Affine, ops::Activation::None, 1.0f, 1.0f});
  Recording rec(ctx);
  op.record(rec, x, x, x);
  rec.submit();
  ASSERT_EQ(rec.records().size(), 1u);
  EXPECT_EQ(rec.records()[0].gpu_ms, -1.0);
}

// The workgroup size each pipeline declares, read from its SPIR-V after specialisation: a fixed
// local_size_x, and local_size_x_id (gemm_broadcast's constant 0) with and without an override.
TEST(Profiler, WorkgroupSizeIsReadFromTheSpecialisedSpirv) {
  const auto& fixed = shaders::blob(ShaderId::elementwise);
  EXPECT_EQ(spirv_local_size(fixed.words, fixed.word_count, {}), (std::array<uint32_t, 3>{64, 1, 1}));
  const auto& shared = shaders::blob(ShaderId::peak_shared);
  EXPECT_EQ(spirv_local_size(shared.words, shared.word_count, {}), (std::array<uint32_t, 3>{128, 1, 1}));
  const auto& spec = shaders::blob(ShaderId::gemm_broadcast);
  EXPECT_EQ(spirv_local_size(spec.words, spec.word_count, {{0, 128}})[0], 128u);
  EXPECT_EQ(spirv_local_size(spec.words, spec.word_count, {{0, 32}, {1, 7}})[0], 32u);
  const uint32_t garbage[6] = {1, 2, 3, 4, 5, 6};
  test::expect_error([&] { spirv_local_size(garbage, 6, {}); }, "not a SPIR-V module");
}

// Pipeline statistics (where the driver has them): every dispatch's counted compute invocations
// equal its groups × workgroup size, exactly; without them nothing is claimed (-1).
TEST(Profiler, PipelineStatisticsAgreeWithEachDispatchsInvocationCount) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  const int n = 1000;  // not a multiple of 64: the last workgroup has idle invocations, still counted
  auto x = test::upload({n, 32}, test::random_vector(n * 32, 1));
  auto w = test::upload({32, 32}, test::random_vector(32 * 32, 2));
  auto y = test::nan_output({n, 32});
  ops::Gemm::Params gp;
  gp.M = n;
  gp.N = 32;
  gp.K = 32;
  gp.bias = false;
  ops::Gemm gemm(ctx, gp);
  ops::Elementwise gelu(ctx, {ops::Elementwise::Kind::Unary, ops::Activation::Gelu});
  Recording rec(ctx, {true});
  gemm.record(rec, x, w, nullptr, nullptr, y, "fc");
  gelu.record(rec, y, y, y, "act");
  rec.submit();
  ASSERT_EQ(rec.records().size(), 2u);
  const auto& act = rec.records()[1];
  // elementwise: 64 invocations per group, groups over n * 32 elements
  EXPECT_EQ(act.declared_invocations, uint64_t(act.groups[0]) * act.groups[1] * act.groups[2] * 64);
  EXPECT_GE(act.declared_invocations, uint64_t(n) * 32);
  if (!ctx.caps().pipeline_statistics) {
    EXPECT_FALSE(rec.counts_invocations());
    for (const auto& r : rec.records()) EXPECT_EQ(r.invocations, -1);
    GTEST_SKIP() << "device '" << ctx.caps().name << "' has no pipelineStatisticsQuery: nothing to check against";
  }
  EXPECT_TRUE(rec.counts_invocations());
  for (int submit = 0; submit < 2; ++submit) {  // re-submission resets the queries
    for (const auto& r : rec.records()) {
      EXPECT_GT(r.declared_invocations, 0u) << r.op;
      EXPECT_EQ(r.invocations, static_cast<int64_t>(r.declared_invocations)) << r.op << " @ " << r.stage;
    }
    rec.submit();
  }
  // Off unless asked for with profiling.
  Recording plain(ctx, {true, false});
  gelu.record(plain, y, y, y, "act");
  plain.submit();
  EXPECT_FALSE(plain.counts_invocations());
  EXPECT_EQ(plain.records()[0].invocations, -1);
}

// VK_KHR_pipeline_executable_properties: where the driver has it, every pipeline reports at least
// one executable with named statistics; where it does not (lavapipe, SwiftShader), nothing.
TEST(Profiler, PipelineExecutableStatisticsWhereTheDriverHasThem) {
  auto& ctx = test::context();
  ops::Elementwise gelu(ctx, {ops::Elementwise::Kind::Unary, ops::Activation::Gelu});
  ASSERT_FALSE(ctx.pipelines().empty());
  const auto stats = pipeline_executable_statistics(ctx, *ctx.pipelines().front());
  if (!ctx.caps().pipeline_executable_info) {
    EXPECT_TRUE(stats.empty());
    GTEST_SKIP() << "device '" << ctx.caps().name << "' has no VK_KHR_pipeline_executable_properties";
  }
  ASSERT_FALSE(stats.empty());
  for (const auto& e : stats) {
    EXPECT_FALSE(e.executable.empty());
    EXPECT_FALSE(e.statistics.empty()) << e.shader << " / " << e.executable;
    for (const auto& s : e.statistics) EXPECT_FALSE(s.name.empty());
  }
}
