// The liveness-based memory plan: tensors alive at the same time never overlap; dead ones reuse.
// pagc-sanitize: host code
#include <gtest/gtest.h>

#include <random>

#include "network/memory_plan.h"

using namespace pagc;

TEST(MemoryPlan, ChainReusesMemory) {
  // a -> b -> c -> d, each live for two consecutive nodes: two buffers suffice.
  std::vector<LiveRange> r = {{1000, 0, 1}, {1000, 1, 2}, {1000, 2, 3}, {1000, 3, 4}};
  MemoryPlan p = plan_memory(r, 256);
  EXPECT_EQ(p.total_bytes, 2u * 1024);
  EXPECT_EQ(p.naive_bytes, 4u * 1024);
}

TEST(MemoryPlan, RandomLifetimesNeverOverlapWhileAlive) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<LiveRange> r;
    for (int i = 0; i < 200; ++i) {
      int a = rng() % 100, b = a + rng() % 20;
      r.push_back({1 + rng() % 100000, a, b});
    }
    MemoryPlan p = plan_memory(r, 256);
    uint64_t peak_live = 0;
    for (int t = 0; t < 120; ++t) {
      uint64_t live = 0;
      for (auto& x : r) if (x.first <= t && t <= x.last) live += (x.bytes + 255) / 256 * 256;
      peak_live = std::max(peak_live, live);
    }
    EXPECT_GE(p.total_bytes, peak_live);
    EXPECT_LT(p.total_bytes, p.naive_bytes);
    for (size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(p.offsets[i] % 256, 0u);
      for (size_t j = i + 1; j < r.size(); ++j) {
        const bool alive_together = r[i].first <= r[j].last && r[j].first <= r[i].last;
        const bool overlap = p.offsets[i] < p.offsets[j] + r[j].bytes && p.offsets[j] < p.offsets[i] + r[i].bytes;
        ASSERT_FALSE(alive_together && overlap) << i << " " << j;
      }
    }
  }
}
