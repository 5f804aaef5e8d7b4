// The Markdown table shared by `pagc profile` and `pagc-bench network --profile`: sorted by GPU
// time, shares of the total, GFLOP/s and GB/s from the counted work, a "(N more)" row past `top`.
// pagc-sanitize: host-only formatting
#include <gtest/gtest.h>

#include "engine/profile_table.h"

namespace pagc {
namespace {

ProfileGroup group(const char* name, int dispatches, double ms, uint64_t flops, uint64_t bytes) {
  ProfileGroup g;
  g.name = name;
  g.dispatches = dispatches;
  g.gpu_ms = ms;
  g.flops = flops;
  g.bytes = bytes;
  return g;
}

TEST(ProfileTable, SortedWithSharesRatesAndARemainderRow) {
  // 2 GFLOP in 4 ms = 500 GFLOP/s; 1 GB in 4 ms = 250 GB/s; shares of 10 ms.
  const std::vector<ProfileGroup> groups = {group("layer_norm", 3, 1.0, 0, 100000000),
                                            group("gemm", 5, 4.0, 2000000000, 1000000000),
                                            group("psa", 2, 2.5, 500000000, 0)};
  const std::string t = profile_table_markdown("by op", groups, 10.0, 2);
  const std::string want =
      "\nby op\n"
      "| name                         | dispatches | GPU ms | share | GFLOP/s | GB/s |\n"
      "|---|---|---|---|---|---|\n"
      "| gemm                         | 5 | 4.00 | 40.0 % | 500.0 | 250.0 |\n"
      "| psa                          | 2 | 2.50 | 25.0 % | 200.0 | 0.0 |\n"
      "| (1 more) | | | | | |\n";
  EXPECT_EQ(t, want);
}

TEST(ProfileTable, ZeroTotalGivesZeroShareNotNaN) {
  const std::string t = profile_table_markdown("t", {group("x", 1, 0.0, 10, 10)}, 0.0, 5);
  EXPECT_NE(t.find("| 0.00 | 0.0 % | 0.0 | 0.0 |"), std::string::npos) << t;
  EXPECT_EQ(t.find("nan"), std::string::npos);
}

}  // namespace
}  // namespace pagc
