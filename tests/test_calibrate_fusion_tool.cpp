// tools/results/calibrate_fusion.py end to end on the tiny golden model (64×128) and 20 pagc-synth
// rooms (/usr/bin/python3 with numpy and PIL; tools/scripts/install_deps.sh --test installs them):
// - its sweep is scored independently here: the same rooms rendered in-process, the engine run with
//   ModelLoadOptions::fusion_weight_max at three grid values, the mean per-image D_f RMSE
//   (metrics/) equals the script's row (1e-5 m: float32 files vs in-memory floats);
// - its choice is the sweep's minimum;
// - --write changes only the header: every tensor byte for byte, pagc.config kept, and the engine
//   then fuses with the chosen w_max (source "model");
// - seeds it must not use (the results test set) are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "api/internal/pagc_internal.h"
#include "metrics/depth_metrics.h"
#include "network/weights/safetensors.h"
#include "synth/synth_sample.h"
#include "child_process.h"
#include "pagc_cli.h"
#include "temp_dir.h"
#include "test_support.h"

using namespace pagc;
namespace fs = std::filesystem;

namespace {

constexpr int kSeed = 810000, kCount = 20;

bool have_python() {
  static const bool ok = std::system("/usr/bin/python3 -c 'import numpy, PIL' > /dev/null 2>&1") == 0;
  return ok;
}

// pagc-synth is built beside pagc.
std::string synth_binary() { return (fs::path(test::pagc_binary()).parent_path() / "pagc-synth").string(); }

std::string tiny_model() { return test::source_dir() + "/tests/data/golden_tiny/weights.safetensors"; }

Engine& engine() {
  static Engine e;  // validation follows $PAGC_VALIDATION, which the test harness sets
  return e;
}

// Mean over the rooms of the per-image D_f RMSE with this w_max (GT depth in (0, 10] m).
double mean_df_rmse(const std::string& model_path, double w_max) {
  ModelLoadOptions o;
  o.fusion_weight_max = w_max;
  Model model(engine(), model_path, o);
  synth::RenderOptions ro;
  ro.width = model.input_width();
  ro.height = model.input_height();
  double sum = 0;
  for (int k = 0; k < kCount; ++k) {
    const synth::SynthSample s = synth::make_synth_sample(kSeed + k, ro);
    const Result r = model.run(s.image.rgb);
    const std::vector<float> gt(s.image.depth.begin(), s.image.depth.end());
    sum += metrics::depth_metrics(r.fused_depth.data(), gt.data(), nullptr, gt.size()).rmse;
  }
  return sum / kCount;
}

test::RunResult run_tool(const std::string& args) {
  const std::string cmd = "/usr/bin/python3 " + test::shell_quote(test::source_dir() + "/tools/results/calibrate_fusion.py") +
                          " --pagc " + test::shell_quote(test::pagc_binary()) + " --synth " +
                          test::shell_quote(synth_binary()) + " --height 64 " + args;
  std::printf("  $ %s\n", cmd.c_str());
  return test::run_command(cmd);
}

}  // namespace

TEST(CalibrateFusionTool, SweepsChoosesAndWritesOnlyTheHeader) {
  if (!have_python()) GTEST_SKIP() << "needs /usr/bin/python3 with numpy and PIL (tools/scripts/install_deps.sh --test)";
  test::TempDir dir("pagc_calibrate_");
  const std::string model = dir.file("tiny.safetensors");
  fs::copy_file(tiny_model(), model);
  const test::RunResult r = run_tool("--model " + test::shell_quote(model) + " --data " +
                                     test::shell_quote(dir.file("synth")) + " --out " + test::shell_quote(dir.file("cal")) +
                                     " --seed " + std::to_string(kSeed) + " --count " + std::to_string(kCount) + " --write");
  ASSERT_EQ(r.exit_code, 0) << r.output << r.error;

  std::ifstream f(dir.file("cal/calibration.json"));
  ASSERT_TRUE(f.good()) << "no calibration.json";
  const nlohmann::json cal = nlohmann::json::parse(f);
  const auto& sweep = cal.at("sweep");
  ASSERT_EQ(sweep.size(), 20u);
  double best = INFINITY;
  for (size_t i = 0; i < sweep.size(); ++i) {
    EXPECT_NEAR(sweep[i].at("w_max").get<double>(), 0.05 * (i + 1), 1e-12);
    best = std::min(best, sweep[i].at("rmse").get<double>());
  }
  const double chosen = cal.at("fusion_weight_max").get<double>();
  const auto row = [&](double w) -> double {
    for (const auto& s : sweep)
      if (std::abs(s.at("w_max").get<double>() - w) < 1e-9) return s.at("rmse").get<double>();
    return NAN;
  };
  EXPECT_EQ(row(chosen), best) << "the chosen w_max is not the sweep's minimum";
  EXPECT_NE(cal.at("tuning_set").get<std::string>().find("seeds 810000-810019"), std::string::npos) << cal.at("tuning_set");

  // Measured: 2.035 m at 0.05 to 1.832 m at 1.0 (the tiny model's random D_b and D_p differ a lot,
  // so the sweep is far from flat and its end, 1.0, is chosen); a flat sweep would test nothing.
  EXPECT_GT(std::abs(row(0.05) - row(1.0)), 0.05);
  // The sweep against the engine itself (the original file, the option), at three grid values.
  for (double w : {0.05, 0.5, 1.0}) {
    SCOPED_TRACE(w);
    EXPECT_NEAR(mean_df_rmse(tiny_model(), w), row(w), 1e-5);
  }

  // --write: the header changed, nothing else.
  const SafeTensors a = SafeTensors::open(tiny_model()), b = SafeTensors::open(model);
  ASSERT_EQ(a.names(), b.names());
  for (const auto& name : a.names()) {
    const TensorInfo &ta = a.info(name), &tb = b.info(name);
    ASSERT_EQ(ta.dtype, tb.dtype) << name;
    ASSERT_EQ(ta.shape, tb.shape) << name;
    ASSERT_EQ(std::memcmp(a.raw_data(name), b.raw_data(name), ta.end - ta.begin), 0) << name;
  }
  EXPECT_EQ(a.metadata().at("pagc.config"), b.metadata().at("pagc.config"));
  Model calibrated(engine(), model);
  EXPECT_EQ(calibrated.fusion_weight_max_source(), "model");
  EXPECT_EQ(calibrated.fusion_weight_max(), chosen);
}

TEST(CalibrateFusionTool, RefusesTheResultsTestSeeds) {
  if (!have_python()) GTEST_SKIP() << "needs /usr/bin/python3 with numpy and PIL (tools/scripts/install_deps.sh --test)";
  test::TempDir dir("pagc_calibrate_");
  const test::RunResult r = run_tool("--model " + test::shell_quote(tiny_model()) + " --out " +
                                     test::shell_quote(dir.file("cal")) + " --seed 899990 --count 20");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.output + r.error).find("overlap the docs/RESULTS.md test seeds 900000..900299: refusing"), std::string::npos)
      << r.output << r.error;
  EXPECT_FALSE(fs::exists(dir.file("cal/calibration.json")));
}
