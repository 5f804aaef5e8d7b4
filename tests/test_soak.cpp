// Soak: 200 consecutive inferences of the tiny golden model in one process through the public API
// (pagc::Engine / pagc::Model, image read from disk every time, manhattan mode so both
// submissions and the host decoding run): every output bit-identical to the first run, resident
// memory after run 200 within 1 % of that after run 10, and no Vulkan object left when the model
// and engine are destroyed (inside the test, so the validation layer's object tracker reports any
// leak while the harness still counts it). Also checks that the tracker does report a leak.
// pagc-sanitize: whole pipeline, repeated
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "engine/validation.h"
#include "api/internal/pagc_internal.h"
#include "panorama/result_layout.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }

long vm_rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return 0;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every number a Result carries (timings aside), compared bit for bit; names the first difference.
std::string first_difference(const Result& a, const Result& b) {
  const std::pair<const char*, const std::vector<float>*> fields[][2] = {
      {{"predicted_depth", &a.predicted_depth}, {"", &b.predicted_depth}},
      {{"fused_depth", &a.fused_depth}, {"", &b.fused_depth}},
      {{"background_depth", &a.background_depth}, {"", &b.background_depth}},
      {{"background_valid", &a.background_valid}, {"", &b.background_valid}},
      {{"fusion_weight", &a.fusion_weight}, {"", &b.fusion_weight}},
      {{"background_prob", &a.background_prob}, {"", &b.background_prob}},
      {{"irregular_prob", &a.irregular_prob}, {"", &b.irregular_prob}},
  };
  for (const auto& f : fields)
    if (!same_bits(*f[0].second, *f[1].second)) return f[0].first;
  if (a.layout.has_value() != b.layout.has_value()) return "layout presence";
  if (a.layout) {
    if (!same_bits(a.layout->corner_logit, b.layout->corner_logit)) return "layout.corner_logit";
    if (!same_bits(a.layout->phi_ceil, b.layout->phi_ceil)) return "layout.phi_ceil";
    if (!same_bits(a.layout->phi_floor, b.layout->phi_floor)) return "layout.phi_floor";
    if (to_geometry(a.layout->decoded).uv_json().dump() != to_geometry(b.layout->decoded).uv_json().dump()) return "layout.decoded corners";
  }
  if (!same_bits(a.camera_height, b.camera_height)) return "camera_height";
  if (!same_bits(a.ceiling_distance, b.ceiling_distance)) return "ceiling_distance";
  if (a.pose_camera_height != b.pose_camera_height) return "pose_camera_height";
  if (a.columns_used != b.columns_used || a.used_polygon != b.used_polygon || a.height_source != b.height_source)
    return "height source / columns / polygon";
  return "";
}

}  // namespace

TEST(Soak, TwoHundredInferencesAreIdenticalWithFlatMemoryAndNoLeakedObjects) {
  constexpr int kRuns = 200;
  const std::string image = tiny_dir() + "/image.png";
  long rss10 = 0, rss200 = 0;
  double ms_total = 0;
  {
    Engine engine;  // validation follows $PAGC_VALIDATION, which the harness sets
    ModelLoadOptions lo;
    lo.mode = FusionMode::Manhattan;
    Model model(engine, tiny_dir() + "/weights.safetensors", lo);
    const Result first = model.run(image);
    ASSERT_FALSE(first.predicted_depth.empty());
    ASSERT_TRUE(first.layout.has_value());
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 2; i <= kRuns; ++i) {
      const Result r = model.run(image);
      const std::string diff = first_difference(r, first);
      ASSERT_EQ(diff, "") << "run " << i << " differs from run 1 in " << diff;
      if (i == 10) rss10 = vm_rss_kib();
      if (i == kRuns) rss200 = vm_rss_kib();
    }
    ms_total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }  // model and engine destroyed here: leaks are reported now, inside this test
  std::printf("[soak] %d runs, %.1f ms per run; VmRSS after run 10: %ld KiB, after run %d: %ld KiB (%+.3f %%)\n",
              kRuns, ms_total / (kRuns - 1), rss10, kRuns, rss200, 100.0 * (rss200 - rss10) / std::max(rss10, 1L));
  if (rss10 == 0) GTEST_SKIP() << "no VmRSS in /proc/self/status";
#if defined(PAGC_ASAN)  // the PAGC_SANITIZE build (CMakeLists.txt)
  // ASan keeps freed memory in its quarantine (and lavapipe frees a lot per submission): RSS then
  // grows by gigabytes without any leak (flat with ASAN_OPTIONS=quarantine_size_mb=0). The
  // Release run checks the growth; LeakSanitizer checks leaks here.
  std::printf("[soak] resident-memory growth not checked under AddressSanitizer\n");
#else
  EXPECT_LE(rss200 - rss10, rss10 / 100) << "resident memory grew from " << rss10 << " KiB to " << rss200 << " KiB";
#endif
}

// The check above relies on the object tracker reporting what is left at vkDestroyDevice.
TEST(Soak, TheValidationLayerReportsAnObjectLeftUndestroyed) {
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = "-";
  auto ctx = std::make_unique<Context>(o);
  if (!ctx->validation_enabled()) GTEST_SKIP() << "validation layer not enabled";
  VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  ci.queueFamilyIndex = ctx->queue_family();
  VkCommandPool leaked = VK_NULL_HANDLE;
  ASSERT_EQ(vkCreateCommandPool(ctx->device(), &ci, nullptr, &leaked), VK_SUCCESS);
  EXPECT_EQ(test::absorb_validation_messages(), 0u);
  validation::clear_recent_messages();
  ctx.reset();  // destroys the device with the pool still alive
  bool named = false;
  for (const auto& m : validation::recent_messages())
    if (m.find("VkCommandPool") != std::string::npos) named = true;
  EXPECT_GE(test::absorb_validation_messages(), 1u) << "the leaked VkCommandPool was not reported";
  EXPECT_TRUE(named) << "no message names the VkCommandPool";
}
