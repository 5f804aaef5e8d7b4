// The roofline (engine/roofline.h), the profile as JSON (engine/profile_document.h) and the
// comparison of two profiles (engine/profile_compare.h) on profiles built by hand, so every
// number has a known answer; the SVG plot is opened in headless Chromium (skipped, saying so,
// without it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "child_process.h"
#include "engine/profile_compare.h"
#include "engine/profile_document.h"
#include "engine/roofline.h"
#include "pagc_cli.h"
#include "temp_dir.h"
#include "test_support.h"

using namespace pagc;

namespace {

DevicePeaks hand_peaks() {
  DevicePeaks p;
  p.fp32_gflops = 100;  // ridge at 100 / 20 = 5 FLOP/B
  p.read_gbps = 10;
  p.texel_gbps = 20;
  p.key = "hand";
  p.lines.push_back({"fp32", 100, "GFLOP/s", "by hand"});
  return p;
}

ProfileGroup group(const std::string& name, double ms, uint64_t flops, uint64_t bytes) {
  ProfileGroup g;
  g.name = name;
  g.dispatches = 1;
  g.gpu_ms = ms;
  g.flops = flops;
  g.bytes = bytes;
  return g;
}

DispatchRecord record(const std::string& op, const std::string& stage, uint64_t flops, uint64_t bytes) {
  DispatchRecord r;
  r.op = op;
  r.stage = stage;
  r.flops = flops;
  r.bytes = bytes;
  r.start_ms = 0;
  return r;
}

// Three dispatches over `runs` runs: gemm (twice) and layer_norm, with the given times per run.
ProfileDocument hand_profile(const std::vector<double>& gemm_ms, const std::vector<double>& norm_ms) {
  std::vector<std::vector<DispatchRecord>> runs;
  for (size_t r = 0; r < gemm_ms.size(); ++r) {
    auto a = record("gemm", "enc.fc1", 100000000, 100000000), b = record("gemm", "enc.fc2", 100000000, 100000000),
         c = record("layer_norm", "dec.norm", 10000000, 100000000);
    a.gpu_ms = b.gpu_ms = gemm_ms[r] / 2;
    c.gpu_ms = norm_ms[r];
    runs.push_back({a, b, c});
  }
  ProfileDocument doc = profile_from_runs(runs, {{"device", "hand"}, {"model", "m"}, {"input", "8x4"}});
  doc.has_peaks = true;
  doc.peaks = hand_peaks();
  return doc;
}

std::string find_chromium() {
  if (const char* c = std::getenv("PAGC_CHROMIUM"); c && *c) return c;
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(c, X_OK) == 0) return c;
  return "";
}

}  // namespace

TEST(Roofline, EachGroupIsPlacedAgainstTheBoundThatApplies) {
  const auto rows = roofline_rows({group("compute", 20, 1000000000, 100000000),   // 10 FLOP/B
                                   group("memory", 100, 100000000, 1000000000),    // 0.1 FLOP/B
                                   group("at_roof", 10, 1000000000, 10000000)},    // 10 ms at 100 GFLOP/s
                                  hand_peaks());
  ASSERT_EQ(rows.size(), 3u);
  // Sorted by the saving at 80 %: memory (100 - 50 / 0.8 = 37.5 ms), compute (20 - 12.5), at_roof (0).
  EXPECT_EQ(rows[0].name, "memory");
  EXPECT_EQ(rows[1].name, "compute");
  EXPECT_EQ(rows[2].name, "at_roof");
  EXPECT_TRUE(rows[0].memory_bound);
  EXPECT_FALSE(rows[1].memory_bound);
  EXPECT_NEAR(rows[0].intensity, 0.1, 1e-12);
  EXPECT_NEAR(rows[0].bound_ms, 50.0, 1e-9);  // 1 GB at the texel roof, 20 GB/s (the better one)
  EXPECT_NEAR(rows[0].fraction, 0.5, 1e-12);
  EXPECT_NEAR(rows[0].saving_ms, 37.5, 1e-9);
  EXPECT_NEAR(rows[1].bound_ms, 10.0, 1e-9);
  EXPECT_NEAR(rows[1].gflops, 50.0, 1e-9);
  EXPECT_NEAR(rows[1].gbps, 5.0, 1e-9);
  EXPECT_NEAR(rows[1].saving_ms, 7.5, 1e-9);
  EXPECT_NEAR(rows[2].fraction, 1.0, 1e-12);
  EXPECT_EQ(rows[2].saving_ms, 0.0);
  const std::string table = roofline_table_markdown("t", rows, 2);
  EXPECT_NE(table.find("| memory                       | 1 | 100.00 | 0.10 | 1.0 | 10.0 | memory | 50.0 % | 37.50 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("(1 more)"), std::string::npos) << table;
}

TEST(Roofline, SvgHasOneLabelledDotPerOpAndRendersInChromium) {
  const auto rows = roofline_rows({group("gemm", 20, 1000000000, 100000000), group("layer_norm", 100, 100000000, 1000000000),
                                   group("copy_only", 1, 0, 1000)},  // no FLOPs: not a dot
                                  hand_peaks());
  const std::string svg = roofline_svg("test <roofline>", rows, hand_peaks());
  auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<g class=\"op\">"), 2u);
  EXPECT_EQ(count("class=\"ridge\""), 1u);
  EXPECT_NE(svg.find("ridge 5.00 FLOP/B"), std::string::npos);
  EXPECT_NE(svg.find("test &lt;roofline&gt;"), std::string::npos);  // escaped
  EXPECT_NE(svg.find(">layer_norm</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">copy_only</text>"), std::string::npos);

  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: the SVG was not opened in a browser";
  test::TempDir dir("pagc_roofline_");
  const std::string path = dir.file("roofline.svg"), png = dir.file("roofline.png");
  std::ofstream(path) << svg;
  const std::string common = "timeout 300 " + test::shell_quote(chromium) +
                             " --headless=new --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                             test::shell_quote(dir.file("profile")) + " --window-size=960,640 ";
  // The DOM Chromium built from the file: the dots and labels are elements of a parsed SVG.
  const auto dom = test::run_cli(common + "--dump-dom " + test::shell_quote("file://" + path));
  ASSERT_EQ(dom.rc, 0) << dom.err;
  EXPECT_NE(dom.out.find("<svg"), std::string::npos) << dom.out.substr(0, 400);
  EXPECT_NE(dom.out.find("gemm</text>"), std::string::npos);
  // The picture: the roof's red and the dots' blue are on it.
  const auto shot = test::run_cli(common + "--screenshot=" + test::shell_quote(png) + " " +
                                  test::shell_quote("file://" + path));
  ASSERT_EQ(shot.rc, 0) << shot.err;
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "no screenshot";
  int red = 0, blue = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      red += p[2] > 150 && p[1] < 90 && p[0] < 90;
      blue += p[0] > 150 && p[2] < 110 && p[1] > 90 && p[1] < 170;
    }
  std::printf("screenshot %dx%d: %d roof-red and %d dot-blue pixels\n", img.cols, img.rows, red, blue);
  EXPECT_GT(red, 300) << "the roof line is not drawn";
  EXPECT_GT(blue, 40) << "the dots are not drawn";
}

TEST(ProfileDocument, JsonRoundTripKeepsEveryRunAndThePeaks) {
  const ProfileDocument doc = hand_profile({10, 12, 11}, {3, 3, 4});
  EXPECT_EQ(doc.runs(), 3u);
  EXPECT_DOUBLE_EQ(doc.dispatches[0].gpu_ms, 5.5);  // median of 5, 6, 5.5
  EXPECT_DOUBLE_EQ(doc.dispatches[2].gpu_ms, 3.0);
  const ProfileDocument back = profile_from_json(nlohmann::json::parse(profile_to_json(doc).dump()));
  ASSERT_EQ(back.dispatches.size(), 3u);
  EXPECT_EQ(back.run_ms, doc.run_ms);
  EXPECT_EQ(back.dispatches[1].stage, "enc.fc2");
  EXPECT_EQ(back.dispatches[2].flops, 10000000u);
  EXPECT_TRUE(back.has_peaks);
  EXPECT_EQ(back.peaks.fp32_gflops, 100.0);
  EXPECT_EQ(back.info.at("input"), "8x4");

  test::expect_error([] { profile_from_json(nlohmann::json::parse(R"({"format":"other"})")); }, "not a pagc profile");
  test::expect_error([] { profile_from_json(nlohmann::json::parse(R"({"format":"pagc-profile","version":2})")); },
                     "version 2");
  nlohmann::json bad = profile_to_json(doc);
  bad["dispatches"][1]["run_ms"] = {1.0};
  test::expect_error([&] { profile_from_json(bad); }, "has 1 run times, the first has 3");
  test::expect_error([] { read_profile_json("/nonexistent/p.json"); }, "cannot read profile");
}

// Integer fields are checked before any conversion: nlohmann's get<uint64_t>() of a fraction, a
// negative number or one past 2^64 (parsed as a double) is undefined behaviour.
TEST(ProfileDocument, IntegerFieldsMustBeWholeNumbersInRange) {
  const nlohmann::json good = profile_to_json(hand_profile({10, 12, 11}, {3, 3, 4}));
  const auto with = [&](const char* field, const char* value) {
    nlohmann::json j = good;
    j["dispatches"][1][field] = nlohmann::json::parse(value);
    return j;
  };
  test::expect_error([&] { profile_from_json(with("flops", "1.5")); }, "dispatch 1: flops must be a whole number from 0 to 18446744073709551615, not 1.5");
  test::expect_error([&] { profile_from_json(with("bytes", "-3")); }, "dispatch 1: bytes must be a whole number");
  test::expect_error([&] { profile_from_json(with("flops", "1e30")); }, "not 1e+30");
  test::expect_error([&] { profile_from_json(with("groups", "[1, 4294967296, 1]")); },
                     "dispatch 1: groups[1] must be a whole number from 0 to 4294967295, not 4294967296");
  test::expect_error([&] { profile_from_json(with("invocations", "\"12\"")); }, "dispatch 1: invocations must be a whole number");
  test::expect_error([&] { profile_from_json(with("declared_invocations", "-1")); }, "declared_invocations must be a whole number");
  nlohmann::json info = good;
  info["info"] = 7;
  test::expect_error([&] { profile_from_json(info); }, "\"info\" is not an object");
  // In range they read exactly, and info fields that are not strings are shown, not thrown on.
  nlohmann::json edge = with("flops", "18446744073709551615");
  edge["dispatches"][1]["invocations"] = -1;
  edge["info"]["device"] = 42;
  const ProfileDocument d = profile_from_json(edge);
  EXPECT_EQ(d.dispatches[1].flops, 18446744073709551615u);
  EXPECT_EQ(d.dispatches[1].invocations, -1);
  EXPECT_EQ(describe_profile(d), "42, m, input 8x4, 3 dispatches, 3 run(s)");
  edge["info"].erase("model");
  EXPECT_EQ(describe_profile(profile_from_json(edge)), "42, ?, input 8x4, 3 dispatches, 3 run(s)");
}

TEST(ProfileCompare, AProfileAgainstItselfIsOneWithinItsNoise) {
  const ProfileDocument doc = hand_profile({10, 12, 11}, {3, 3, 4});
  const auto rows = compare_profiles(doc, doc, GroupBy::Op);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    EXPECT_DOUBLE_EQ(r.ratio, 1.0) << r.name;
    EXPECT_EQ(r.verdict, "within noise") << r.name;
    EXPECT_DOUBLE_EQ(r.a_fraction, r.b_fraction);
  }
  // gemm per run 10, 12, 11: half the range over the median = 1 / 11, both sides: sqrt(2) / 11.
  const auto gemm = rows[0].name == "gemm" ? rows[0] : rows[1];
  EXPECT_NEAR(gemm.noise, std::sqrt(2.0) / 11.0, 1e-12);
  // Its bound: 0.2 GB at 20 GB/s = 10 ms (0.2 GFLOP at 100 GFLOP/s is 2 ms), over the median 11 ms.
  EXPECT_NEAR(gemm.a_fraction, 10.0 / 11.0, 1e-9);
  const std::string table = compare_table_markdown("t", rows, 10);
  EXPECT_NE(table.find("| 11.00 | 11.00 | 1.00 | ± 12.9 % | within noise | 90.9 % | 90.9 % | +0.0 pt |"),
            std::string::npos)
      << table;
}

TEST(ProfileCompare, AChangeIsOnlyCalledOneWhenItIsLargerThanTheNoise) {
  const ProfileDocument a = hand_profile({10, 10.2, 9.8}, {3, 3.3, 2.7});   // gemm ±2 %, layer_norm ±10 %
  const ProfileDocument b = hand_profile({5, 5.1, 4.9}, {3.1, 3.4, 2.8});   // gemm 2x faster, layer_norm +3 %
  const auto rows = compare_profiles(a, b, GroupBy::Op);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "gemm");  // the largest change first
  EXPECT_NEAR(rows[0].ratio, 0.5, 1e-12);
  EXPECT_EQ(rows[0].verdict, "faster");
  EXPECT_NEAR(rows[0].b_fraction - rows[0].a_fraction, 10.0 / 5.0 - 10.0 / 10.0, 1e-9);
  EXPECT_EQ(rows[1].name, "layer_norm");
  EXPECT_NEAR(rows[1].ratio, 3.1 / 3.0, 1e-12);
  EXPECT_EQ(rows[1].verdict, "within noise");  // 3 % against about 14 % of noise
  EXPECT_GT(rows[1].noise, 0.1);

  // By stage: stages only one side has are named as such.
  ProfileDocument c = b;
  c.dispatches[2].stage = "other.norm";
  const auto stages = compare_profiles(a, c, GroupBy::TopStage);
  std::map<std::string, std::string> verdict;
  for (const auto& r : stages) verdict[r.name] = r.verdict;
  EXPECT_EQ(verdict["dec"], "only in A");
  EXPECT_EQ(verdict["other"], "only in B");
  EXPECT_EQ(verdict["enc"], "faster");
}
