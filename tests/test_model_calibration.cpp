// A model file's pagc.calibration (network/model_calibration.h): the parser's accepted and
// refused documents, and, on the tiny golden model rewritten with a calibration, that the engine
// fuses with the file's w_max unless ModelLoadOptions::fusion_weight_max overrides it.
// pagc-sanitize: JSON parse, model load with metadata
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "api/internal/pagc_internal.h"
#include "network/model_calibration.h"
#include "network/weights/safetensors.h"
#include "network/weights/safetensors_writer.h"
#include "temp_dir.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }
std::string tiny_model() { return tiny_dir() + "/weights.safetensors"; }

// The refusal's message, or "" when the text parses.
std::string refusal(const std::string& text) {
  try {
    parse_calibration_json(text);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile) << e.what();
    return e.what();
  }
  return "";
}

// The tiny model's tensors and metadata, plus pagc.calibration = `calibration` (raw JSON text).
void write_with_calibration(const std::string& path, const std::string& calibration) {
  const SafeTensors st = SafeTensors::open(tiny_model());
  SafeTensorsWriter w;
  for (const auto& name : st.names()) w.add_copy(st, name);
  for (const auto& [k, v] : st.metadata()) w.set_metadata(k, v);
  w.set_metadata("pagc.calibration", calibration);
  w.write(path);
}

Engine& engine() {
  static Engine e;  // validation follows $PAGC_VALIDATION, which the test harness sets
  return e;
}

}  // namespace

TEST(ModelCalibration, ParsesTheFieldsItReadsAndIgnoresTheRest) {
  const ModelCalibration c = parse_calibration_json(
      R"({"fusion_weight_max": 0.35, "tuning_set": "pagc-synth seeds 810000-810199", "criterion": "x",)"
      R"( "sweep": [{"w_max": 0.05, "rmse": 0.26}], "d_p": {"rmse": 0.2625}})");
  ASSERT_TRUE(c.fusion_weight_max.has_value());
  EXPECT_EQ(*c.fusion_weight_max, 0.35);
  EXPECT_EQ(c.tuning_set, "pagc-synth seeds 810000-810199");
  EXPECT_FALSE(c.empty());
  EXPECT_TRUE(parse_calibration_json("{}").empty());
  EXPECT_EQ(*parse_calibration_json(R"({"fusion_weight_max": 1})").fusion_weight_max, 1.0);  // an integer is a number
  // calibration_json writes what the parser reads back.
  const ModelCalibration back = parse_calibration_json(calibration_json(c));
  EXPECT_EQ(*back.fusion_weight_max, 0.35);
  EXPECT_EQ(back.tuning_set, c.tuning_set);
}

TEST(ModelCalibration, RefusesBadDocumentsNamingTheProblem) {
  EXPECT_NE(refusal("{").find("pagc.calibration: not valid JSON"), std::string::npos) << refusal("{");
  EXPECT_NE(refusal("[0.5]").find("must be a JSON object"), std::string::npos) << refusal("[0.5]");
  for (const char* bad : {"0", "-0.2", "1.0001", "1e400"}) {
    SCOPED_TRACE(bad);
    const std::string msg = refusal(std::string(R"({"fusion_weight_max": )") + bad + "}");
    if (std::string(bad) == "1e400") {  // out of double range: the JSON parser refuses it first
      EXPECT_NE(msg.find("pagc.calibration:"), std::string::npos) << msg;
    } else {
      EXPECT_NE(msg.find("'fusion_weight_max' must be in (0, 1], found " + std::string(bad)), std::string::npos) << msg;
    }
  }
  EXPECT_NE(refusal(R"({"fusion_weight_max": "0.5"})").find("'fusion_weight_max' must be a number, found \"0.5\""),
            std::string::npos);
  EXPECT_NE(refusal(R"({"fusion_weight_max": null})").find("must be a number"), std::string::npos);
  EXPECT_NE(refusal(R"({"tuning_set": 3})").find("'tuning_set' must be a string"), std::string::npos);
  const std::string deep = std::string(20, '[') + std::string(20, ']');
  EXPECT_NE(refusal(R"({"x": )" + deep + "}").find("nests deeper than"), std::string::npos);
}

TEST(ModelCalibration, AFileWithoutOneHasNone) {
  EXPECT_TRUE(load_model_calibration(SafeTensors::open(tiny_model())).empty());
}

// Fusion with the file's w_max = 0.5: w is half the uncalibrated model's (bit for bit: one float
// multiply by 0.5 is exact), D_f = w·D_b + (1 − w)·D_p (1e-5 m + 1e-6 relative, as test_cli),
// D_p and D_b unchanged; an option of 1 restores the uncalibrated run exactly.
TEST(ModelCalibration, TheEngineFusesWithTheFilesWeightMaxUnlessAnOptionSaysOtherwise) {
  test::TempDir dir;
  const std::string path = dir.file("calibrated.safetensors");
  write_with_calibration(path, R"({"fusion_weight_max": 0.5, "tuning_set": "test"})");

  Model plain(engine(), tiny_model());
  EXPECT_EQ(plain.fusion_weight_max(), 1.0);
  EXPECT_EQ(plain.fusion_weight_max_source(), "default");
  Model calibrated(engine(), path);
  EXPECT_EQ(calibrated.fusion_weight_max(), 0.5);
  EXPECT_EQ(calibrated.fusion_weight_max_source(), "model");
  EXPECT_EQ(internal::calibration(calibrated).tuning_set, "test");
  ModelLoadOptions one;
  one.fusion_weight_max = 1.0;
  Model overridden(engine(), path, one);
  EXPECT_EQ(overridden.fusion_weight_max(), 1.0);
  EXPECT_EQ(overridden.fusion_weight_max_source(), "option");

  const std::string img = tiny_dir() + "/image.png";
  const Result a = plain.run(img), b = calibrated.run(img), c = overridden.run(img);
  ASSERT_EQ(a.fusion_weight.size(), b.fusion_weight.size());
  ASSERT_FALSE(a.background_depth.empty());
  EXPECT_EQ(a.predicted_depth, b.predicted_depth);
  EXPECT_EQ(a.background_depth, b.background_depth);
  int fused = 0, bad_w = 0, bad_df = 0;
  for (size_t i = 0; i < a.fusion_weight.size(); ++i) {
    fused += a.fusion_weight[i] > 0.1f;
    bad_w += b.fusion_weight[i] != 0.5f * a.fusion_weight[i];
    const double w = b.fusion_weight[i];
    const double want = w * b.background_depth[i] + (1 - w) * b.predicted_depth[i];
    bad_df += std::abs(b.fused_depth[i] - want) > 1e-5 + 1e-6 * std::abs(want);
  }
  EXPECT_GT(fused, int(a.fusion_weight.size() / 10)) << "the tiny model must fuse somewhere for this to test anything";
  EXPECT_EQ(bad_w, 0);
  EXPECT_EQ(bad_df, 0);
  EXPECT_EQ(c.fusion_weight, a.fusion_weight);
  EXPECT_EQ(c.fused_depth, a.fused_depth);
}

TEST(ModelCalibration, ABadCalibrationOrOptionIsAClearError) {
  test::TempDir dir;
  const std::string path = dir.file("bad.safetensors");
  write_with_calibration(path, R"({"fusion_weight_max": 1.5})");
  try {
    Model m(engine(), path);
    FAIL() << "a calibration of 1.5 was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile);
    EXPECT_NE(std::string(e.what()).find("safetensors '" + path + "': pagc.calibration: 'fusion_weight_max' must be in (0, 1]"),
              std::string::npos)
        << e.what();
  }
  for (double w : {0.0, -1.0, 1.5, double(NAN)}) {
    SCOPED_TRACE(w);
    ModelLoadOptions o;
    o.fusion_weight_max = w;
    try {
      Model m(engine(), tiny_model(), o);
      FAIL() << "fusion_weight_max " << w << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("fusion weight max"), std::string::npos) << e.what();
    }
  }
}
