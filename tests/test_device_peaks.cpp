// Device peaks (engine/device_peaks.h): every microkernel gives a positive number with its method;
// the fp32 peak is at least what a real GEMM reaches on the same device (a peak below a real
// kernel would be a broken microkernel); the cache beside the pipeline cache is used when its key
// matches and ignored when it does not.
// pagc-portability: the microkernels must run (and be faster than a GEMM) on every driver
#include <gtest/gtest.h>

#include <fstream>

#include "engine/context.h"
#include "engine/device_peaks.h"
#include "engine/device_peaks_cache.h"
#include "ops/gemm.h"
#include "temp_dir.h"
#include "device_tensor.h"
#include "test_support.h"

using namespace pagc;

namespace {

// The best GFLOP/s of a 1024x256x256 GEMM over 5 profiled submissions.
double best_gemm_gflops(Context& ctx) {
  ops::Gemm::Params gp;
  gp.M = 1024;
  gp.N = 256;
  gp.K = 256;
  auto a = test::upload({1024, 256}, test::random_vector(1024 * 256, 1));
  auto w = test::upload({256, 256}, test::random_vector(256 * 256, 2));
  auto b = test::upload({256}, test::random_vector(256, 3));
  auto c = test::nan_output({1024, 256});
  ops::Gemm gemm(ctx, gp);
  Recording rec(ctx, {true});
  gemm.record(rec, a, w, b.ptr(), nullptr, c, "peak_check");
  double best = 0;
  for (int i = 0; i < 5; ++i) {
    rec.submit();
    for (const auto& r : rec.records()) best = std::max(best, r.flops / (r.gpu_ms * 1e6));
  }
  return best;
}

const DevicePeaks& peaks() {
  static const DevicePeaks p = measure_device_peaks(test::context());
  return p;
}

}  // namespace

TEST(DevicePeaks, EveryPeakIsMeasuredWithItsMethod) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  const DevicePeaks& p = peaks();
  std::printf("%s", p.table_markdown().c_str());
  EXPECT_GT(p.fp32_gflops, 0.1);
  EXPECT_GT(p.read_gbps, 0.1);
  EXPECT_GT(p.copy_gbps, 0.1);
  EXPECT_GT(p.texel_gbps, 0.1);
  EXPECT_GT(p.shared_gbps, 0.1);
  EXPECT_GT(p.dispatch_us, 0.0);
  EXPECT_GE(p.barrier_us, 0.0);  // may be below the noise of the difference it is measured by
  EXPECT_LT(p.dispatch_us, 1e5);
  EXPECT_EQ(p.fp16_gflops > 0, ctx.caps().fp16_arithmetic);
  ASSERT_EQ(p.lines.size(), 8u);
  for (const auto& l : p.lines) EXPECT_FALSE(l.method.empty()) << l.name;
  EXPECT_EQ(p.lines[0].name, "fp32");
  EXPECT_EQ(p.lines[0].value, p.fp32_gflops);
  EXPECT_NE(p.table_markdown().find("| fp32 |"), std::string::npos);
}

TEST(DevicePeaks, Fp32PeakIsAtLeastWhatAGemmReaches) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  const double gemm = best_gemm_gflops(ctx);
  std::printf("fp32 peak %.1f GFLOP/s, GEMM 1024x256x256 best %.1f GFLOP/s\n", peaks().fp32_gflops, gemm);
  EXPECT_GT(gemm, 0.0);
  EXPECT_GE(peaks().fp32_gflops, gemm);
}

TEST(DevicePeaks, CacheIsUsedWhenTheKeyMatchesAndIgnoredOtherwise) {
  if (!test::context().caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  test::TempDir dir("pagc_peaks_");
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = dir.path().string();
  Context ctx(o);
  const DevicePeaks first = load_or_measure_device_peaks(ctx);
  EXPECT_FALSE(first.from_cache);
  EXPECT_EQ(first.key, device_peaks_key(ctx.caps()));
  char name[64];
  std::snprintf(name, sizeof name, "device_peaks_%04x_%04x.json", ctx.caps().vendor_id, ctx.caps().device_id);
  const std::string path = dir.file(name);
  ASSERT_TRUE(std::filesystem::exists(path));
  const DevicePeaks again = load_or_measure_device_peaks(ctx);
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.fp32_gflops, first.fp32_gflops);
  EXPECT_EQ(again.read_gbps, first.read_gbps);
  EXPECT_EQ(again.lines.size(), first.lines.size());

  // Another driver's (or build's) numbers are not used: a changed key means measuring again.
  nlohmann::json j = device_peaks_to_json(first);
  j["key"] = "another driver";
  j["fp32_gflops"] = 1e9;
  std::ofstream(path, std::ios::trunc) << j.dump();
  const DevicePeaks other = load_or_measure_device_peaks(ctx);
  EXPECT_FALSE(other.from_cache);
  EXPECT_LT(other.fp32_gflops, 1e8);

  // A garbage file is a warning and a new measurement, not a crash.
  std::ofstream(path, std::ios::trunc) << "{ not json";
  EXPECT_FALSE(load_or_measure_device_peaks(ctx).from_cache);
  EXPECT_TRUE(load_or_measure_device_peaks(ctx, /*remeasure=*/false).from_cache);
  EXPECT_FALSE(load_or_measure_device_peaks(ctx, /*remeasure=*/true).from_cache);
}

TEST(DevicePeaks, MalformedJsonIsAClearError) {
  test::expect_error([] { device_peaks_from_json(nlohmann::json::parse(R"({"key":"x"})")); }, "device peaks JSON");
}
