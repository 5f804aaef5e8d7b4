// `pagc-bench network --profile --roofline --json` on a small seeded network (64x128): the roofline
// tables and a profile document that `pagc profile --from` and `--compare` read; the options are
// refused without --profile.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "child_process.h"
#include "pagc_cli.h"
#include "read_file.h"
#include "temp_dir.h"

using namespace pagc;
using test::shell_quote;

namespace {
std::string bench_binary() {
  const char* dir = std::getenv("PAGC_BINARY_DIR");
  return std::string(dir ? dir : "build") + "/bin/pagc-bench";
}
}  // namespace

TEST(BenchRooflineCli, SmallNetworkGivesRooflineTablesAndAProfileDocument) {
  test::TempDir dir("pagc_bench_roofline_");
  const std::string json = dir.file("b.json");
  const auto r = test::run_command("PAGC_CACHE_DIR=" + shell_quote(dir.file("cache")) + " " + bench_binary() +
                                   " network --size 64 --runs 2 --warmup 0 --profile --roofline --json " +
                                   shell_quote(json));
  ASSERT_EQ(r.exit_code, 0) << r.error;
  for (const char* s : {"device peaks (measured now)", "roofline over the medians of 2 runs", "roofline by op",
                        "roofline by stage", "| gemm ", "profile: "})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << " not in\n" << r.output;
  const auto j = nlohmann::json::parse(test::read_file(json));
  EXPECT_EQ(j.at("info").at("input"), "128x64");
  EXPECT_EQ(j.at("info").at("runs"), 2);
  ASSERT_FALSE(j.at("dispatches").empty());
  for (const auto& d : j["dispatches"]) EXPECT_EQ(d.at("run_ms").size(), 2u);
  EXPECT_GT(j.at("peaks").at("fp32_gflops").get<double>(), 0.0);

  const auto from = test::run_pagc("profile --from " + shell_quote(json));
  ASSERT_EQ(from.rc, 0) << from.err;
  EXPECT_NE(from.out.find("roofline by op"), std::string::npos) << from.out;
  const auto self = test::run_pagc("profile --compare " + shell_quote(json) + " " + shell_quote(json));
  ASSERT_EQ(self.rc, 0) << self.err;
  EXPECT_NE(self.out.find("| 1.00 | ±"), std::string::npos) << self.out;
  EXPECT_EQ(self.out.find("| faster |"), std::string::npos) << self.out;
  EXPECT_EQ(self.out.find("| slower |"), std::string::npos) << self.out;
  EXPECT_NE(self.out.find("| within noise |"), std::string::npos) << self.out;
}

TEST(BenchRooflineCli, RooflineOptionsNeedProfile) {
  const auto r = test::run_command(bench_binary() + " network --size 64 --runs 1 --roofline");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("need --profile"), std::string::npos) << r.error;
}
