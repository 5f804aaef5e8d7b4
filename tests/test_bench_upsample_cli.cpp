// `pagc-bench upsample` as a user runs it: a small size prints the three timing rows with
// positive times and the check line with a small edge-aware vs bilinear difference (a rendered
// room differs from bilinear only near depth jumps: well under 0.1 m on average); bad sizes are a
// clear error (exit 3) naming the option, with no table printed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <string>

#include "child_process.h"

namespace {

std::string bench_binary() {
  const char* dir = std::getenv("PAGC_BINARY_DIR");
  return std::string(dir ? dir : "build") + "/bin/pagc-bench";
}

double row_median_ms(const std::string& out, const std::string& row) {
  const std::regex re("\\| " + row + " \\| ([0-9.]+) \\|");
  std::smatch m;
  if (!std::regex_search(out, m, re)) return -1;
  return std::stod(m[1]);
}

TEST(BenchUpsampleCli, PrintsRowsAndTheCheck) {
  const auto r = pagc::test::run_command(bench_binary() + " upsample --from 64x32 --to 256x128 --runs 2 --rounds 1");
  ASSERT_EQ(r.exit_code, 0) << r.how_it_ended() << "\n" << r.output << r.error;
  EXPECT_GT(row_median_ms(r.output, "bilinear \\(baseline\\)"), 0.0) << r.output;
  EXPECT_GT(row_median_ms(r.output, "edge-aware \\(joint bilateral\\)"), 0.0) << r.output;
  EXPECT_GT(row_median_ms(r.output, "edge-aware \\+ guide downsampling"), 0.0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("mean \\|edge-aware - bilinear\\| ([0-9.]+) m")))
      << r.output;
  const double diff = std::stod(m[1]);
  EXPECT_GE(diff, 0.0);
  EXPECT_LT(diff, 0.1);
}

TEST(BenchUpsampleCli, BadSizesAreClearErrors) {
  for (const auto& [args, named] : {std::pair{"--from 100x40", "--from '100x40'"},
                                    std::pair{"--to big", "--to 'big'"},
                                    std::pair{"--from 512x256 --to 256x128", "smaller than --from"},
                                    std::pair{"--runs 0", "--runs"}}) {
    const auto r = pagc::test::run_command(bench_binary() + " upsample " + args);
    EXPECT_EQ(r.exit_code, 3) << args << ": " << r.how_it_ended();
    EXPECT_NE(r.error.find(named), std::string::npos) << args << ": " << r.error;
    EXPECT_EQ(r.output.find("| one depth map"), std::string::npos) << args;
  }
}

}  // namespace
