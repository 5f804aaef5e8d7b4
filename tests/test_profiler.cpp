// Per-dispatch timestamps and the Chrome trace: one event per dispatch, valid JSON.
// pagc-sanitize: engine host code
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/profile_report.h"
#include "ops/elementwise.h"
#include "ops/gemm.h"
#include "test_support.h"

using namespace pagc;

TEST(Profiler, TraceHasOneEventPerDispatchWithTimes) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  const int n = 256;
  Tensor x = test::tensor_from({n, 32}, test::random_vector(n * 32, 1));
  Tensor w = test::tensor_from({32, 32}, test::random_vector(32 * 32, 2));
  Tensor b = test::tensor_from({32}, test::random_vector(32, 3));
  Tensor y = test::nan_tensor({n, 32});
  ops::Gemm::Params gp;
  gp.M = n;
  gp.N = 32;
  gp.K = 32;
  ops::Gemm gemm(ctx, gp);
  ops::Elementwise gelu(ctx, {ops::Elementwise::Kind::Unary, ops::Activation::Gelu});
  Recording rec(ctx, {true});
  gemm.record(rec, x, w, &b, nullptr, y, "block0.fc1");
  gelu.record(rec, y, y, y, "block0.act");
  gemm.record(rec, y, w, &b, nullptr, x, "block0.fc2");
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
  ASSERT_EQ(doc["traceEvents"].size(), 3u);
  EXPECT_EQ(doc["traceEvents"][0]["name"], "gemm");
  EXPECT_EQ(doc["traceEvents"][1]["cat"], "block0.act");
  EXPECT_EQ(doc["traceEvents"][0]["ph"], "X");
  // Events are in submission order on one timeline.
  EXPECT_LE(doc["traceEvents"][0]["ts"].get<double>(), doc["traceEvents"][2]["ts"].get<double>());
  std::filesystem::remove(path);

  auto by_op = group_records(rec.records(), GroupBy::Op);
  ASSERT_EQ(by_op.size(), 2u);
  auto by_top = group_records(rec.records(), GroupBy::TopStage);
  ASSERT_EQ(by_top.size(), 1u);
  EXPECT_EQ(by_top[0].name, "block0");
  EXPECT_EQ(by_top[0].dispatches, 3);
  for (auto t : {x, w, b, y}) test::release(t);
}

TEST(Profiler, OffByDefaultRecordsNoTimes) {
  auto& ctx = test::context();
  Tensor x = test::tensor_from({16}, std::vector<float>(16, 1.0f));
  ops::Elementwise op(ctx, {ops::Elementwise::Kind::Affine, ops::Activation::None, 1.0f, 1.0f});
  Recording rec(ctx);
  op.record(rec, x, x, x);
  rec.submit();
  ASSERT_EQ(rec.records().size(), 1u);
  EXPECT_EQ(rec.records()[0].gpu_ms, -1.0);
  test::release(x);
}
