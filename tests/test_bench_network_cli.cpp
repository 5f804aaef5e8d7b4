// `pagc-bench network --cold` as a user runs it, on a small seeded network: each kernel family
// reports itself, the number of pipelines it created (fast-start: fewer, its kernels are shared
// across layer shapes), positive prepare and first-run times, and the fresh cache folders it used,
// which are gone afterwards; both families print the same network depth (mean D_p to 4 digits).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "child_process.h"

namespace {

std::string bench_binary() {
  const char* dir = std::getenv("PAGC_BINARY_DIR");
  return std::string(dir ? dir : "build") + "/bin/pagc-bench";
}

std::string match(const std::string& out, const std::string& re) {
  std::smatch m;
  return std::regex_search(out, m, std::regex(re)) ? m[1].str() : "";
}

}  // namespace

TEST(BenchNetworkCli, ColdRunReportsPipelinesAndFreshCaches) {
  int pipelines[2] = {0, 0};
  std::string depth[2];
  const char* families[2] = {"fast-start", "fast-run"};
  for (int i = 0; i < 2; ++i) {
    const auto r = pagc::test::run_command(bench_binary() + " network --size 64 --embed-dim 16 --runs 1 --warmup 1 --cold --kernels " +
                                           families[i]);
    ASSERT_EQ(r.exit_code, 0) << r.how_it_ended() << "\n" << r.output << r.error;
    ASSERT_NE(r.output.find(std::string("kernels ") + families[i] + ";"), std::string::npos) << r.output;
    pipelines[i] = std::atoi(match(r.output, "; ([0-9]+) pipelines created").c_str());
    EXPECT_GT(pipelines[i], 5) << r.output;
    const std::string dir = match(r.output, "caches: fresh \\((/tmp/pagc-bench-cold-[A-Za-z0-9]+), --cold\\)");
    ASSERT_FALSE(dir.empty()) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir)) << dir << " was left behind";
    EXPECT_GT(std::stod(match(r.output, "prepare \\(graph, pipelines, record\\) ([0-9.]+) s")), 0.0) << r.output;
    const double first = std::stod(match(r.output, "first run \\(includes [^)]*\\): ([0-9.]+) s"));
    EXPECT_GT(first, 0.0) << r.output;
    // The steady state includes the context, load, prepare and the first run.
    const std::string steady = match(r.output, "time to the steady state \\([^)]*\\): ([0-9.]+) s");
    ASSERT_FALSE(steady.empty()) << r.output;
    EXPECT_GE(std::stod(steady), first) << r.output;
    depth[i] = match(r.output, "D_p mean ([0-9.]+) m");
    EXPECT_FALSE(depth[i].empty()) << r.output;
  }
  EXPECT_LT(pipelines[0], pipelines[1]);
  EXPECT_EQ(depth[0], depth[1]);
}

TEST(BenchNetworkCli, UnknownKernelFamilyIsAClearError) {
  const auto r = pagc::test::run_command(bench_binary() + " network --size 64 --kernels fastest");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.output + r.error).find("fastest"), std::string::npos) << r.output << r.error;
  EXPECT_EQ(r.output.find("first run"), std::string::npos) << r.output;
}
