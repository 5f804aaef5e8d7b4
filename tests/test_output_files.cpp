// The library writes exactly the files `pagc infer` writes (api/photo_inference.h +
// api/output_files.h, the C++ user's path to them): the built CLI and this process run the tiny
// golden model (all four decoders) on the same photos with the same options, and every file must
// be the same byte for byte. summary.json is compared as JSON without its timings (they differ
// run to run) and with the output directory taken out of its paths. Three configurations cover
// every row of the output table: an upsampled photo with --save-raw and --camera-height, a
// partial panorama (--vfov) at the model's size, and --align.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "api/output_files.h"
#include "api/photo_inference.h"
#include "child_process.h"
#include "pagc_cli.h"
#include "read_file.h"
#include "temp_dir.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pagc;

namespace {

std::string tiny_model() { return test::source_dir() + "/tests/data/golden_tiny/weights.safetensors"; }
std::string tiny_image() { return test::source_dir() + "/tests/data/golden_tiny/image.png"; }

// Every regular file directly in `dir`: name → bytes.
std::map<std::string, std::string> files_in(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = test::read_file(e.path().string());
  return out;
}

// summary.json without what differs between two runs of the same inference: the timings, and the
// output directory in the listed paths.
nlohmann::json comparable_summary(const std::string& text, const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(text);
  j.erase("timings_ms");
  for (auto& [kind, path] : j["outputs"].items()) {
    std::string p = path.get<std::string>();
    EXPECT_EQ(p.rfind(dir, 0), 0u) << kind << ": " << p << " is not under " << dir;
    path = p.substr(dir.size());
  }
  return j;
}

struct Case {
  const char* name;
  std::string cli_flags;  // shell words for `pagc infer`
  PhotoOptions photo;
  OutputPlan plan;
};

class OutputFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    photos_ = new test::TempDir("pagc_photos_");
    // 256×128 (twice the model's grid: the maps are upsampled) and a 90° band of it (256×64).
    cv::Mat img = cv::imread(tiny_image(), cv::IMREAD_COLOR), big, band;
    ASSERT_FALSE(img.empty()) << tiny_image();
    cv::resize(img, big, cv::Size(256, 128), 0, 0, cv::INTER_CUBIC);
    ASSERT_TRUE(cv::imwrite(photos_->file("room.png"), big));
    ASSERT_TRUE(cv::imwrite(photos_->file("band.png"), big.rowRange(32, 96)));
  }
  static void TearDownTestSuite() { delete photos_; }

  // `pagc infer` into one directory, the library into another; then file by file.
  void expect_same_files(const Case& c, const std::string& photo) {
    test::TempDir cli_dir("pagc_cli_out_"), lib_dir("pagc_lib_out_");
    const test::CliRun r = test::run_pagc("infer " + test::shell_quote(tiny_model()) + " " + test::shell_quote(photo) +
                                          " -o " + test::shell_quote(cli_dir.path().string()) + " " + c.cli_flags);
    ASSERT_EQ(r.rc, 0) << c.name << ": " << r.err;
    for (const auto& [errors, warnings] : r.validation_reports) EXPECT_EQ(errors + "/" + warnings, "0/0") << r.err;

    Engine engine;
    Model model(engine, tiny_model());
    OutputPlan plan = c.plan;
    plan.directory = lib_dir.path().string();
    plan.stem = fs::path(photo).stem().string();
    const output::InferenceSummary s = write_inference_files(infer_photo(model, photo, c.photo), model, plan);

    const auto cli = files_in(cli_dir.path()), lib = files_in(lib_dir.path());
    ASSERT_GE(cli.size(), 15u) << c.name;
    EXPECT_EQ(s.outputs.size() + 1, lib.size()) << c.name << ": the summary lists every file but itself";
    for (const auto& [name, bytes] : cli) {
      const auto it = lib.find(name);
      if (it == lib.end()) {
        ADD_FAILURE() << c.name << ": the library did not write " << name;
      } else if (name.size() > 13 && name.compare(name.size() - 13, 13, ".summary.json") == 0) {
        EXPECT_EQ(comparable_summary(bytes, cli_dir.path().string()).dump(1),
                  comparable_summary(it->second, lib_dir.path().string()).dump(1))
            << c.name << ": " << name;
      } else {
        EXPECT_TRUE(bytes == it->second) << c.name << ": " << name << " differs (" << bytes.size() << " vs "
                                         << it->second.size() << " bytes)";
      }
    }
    for (const auto& [name, bytes] : lib) EXPECT_TRUE(cli.count(name)) << c.name << ": only the library wrote " << name;
    // Every file written is described in the one list the CLI's help prints.
    const std::string list = output_file_list();
    const test::CliRun help = test::run_pagc("infer --help");
    EXPECT_NE(help.out.find(list), std::string::npos) << "pagc infer --help does not print output_file_list()";
    for (const auto& [name, bytes] : lib) {
      const std::string suffix = name.substr(plan.stem.size());
      EXPECT_NE(list.find(" " + suffix + " "), std::string::npos) << c.name << ": " << suffix << " is not described";
    }
  }

  static test::TempDir* photos_;
};
test::TempDir* OutputFiles::photos_ = nullptr;

TEST_F(OutputFiles, UpsampledPhotoWithRawMapsAndAKnownCameraHeight) {
  Case c{"upsampled", "--save-raw --camera-height 1.6", {}, {}};
  c.photo.camera_height = 1.6;
  c.plan.save_raw = true;
  expect_same_files(c, photos_->file("room.png"));
}

TEST_F(OutputFiles, PartialPanoramaAtTheModelsSize) {
  Case c{"vfov", "--vfov 90 --output-size model --ply-stride 3 --mesh-stride 5 --mask-nadir 20 --preview-max 4",
         {}, {}};
  c.photo.vfov = 90;
  c.photo.original_size = false;
  c.plan.ply_stride = 3;
  c.plan.mesh_stride = 5;
  c.plan.mask_nadir = 20;
  c.plan.preview_max = 4;
  expect_same_files(c, photos_->file("band.png"));
}

TEST_F(OutputFiles, AlignedPhoto) {
  Case c{"align", "--align=lines", {}, {}};
  c.photo.align = "lines";
  expect_same_files(c, photos_->file("room.png"));
}

// What the library throws for an unusable photo: pagc::Error of the kind the CLI maps to "bad
// input" (exit 3, the batch goes on), naming the problem.
ErrorKind kind_of(const std::function<void()>& f, std::string& message) {
  try {
    f();
  } catch (const Error& e) {
    message = e.what();
    return e.kind();
  }
  message = "no error";
  return ErrorKind::Internal;
}

TEST_F(OutputFiles, AnUnusablePhotoIsAnErrorNamingIt) {
  Engine engine;
  Model model(engine, tiny_model());
  PhotoOptions o;
  o.vfov = 170;  // a 256×64 band at square pixels covers 90°, not 170°
  std::string m;
  EXPECT_EQ(kind_of([&] { infer_photo(model, photos_->file("band.png"), o); }, m), ErrorKind::InvalidArgument) << m;
  EXPECT_NE(m.find("170"), std::string::npos) << m;
  EXPECT_EQ(kind_of([&] { infer_photo(model, photos_->file("missing.png"), {}); }, m), ErrorKind::BadFile) << m;
  EXPECT_NE(m.find("missing.png"), std::string::npos) << m;
  // The host-memory bound: 256×128 = 32768 pixels at the photo's size past a limit of 32767,
  // refused before anything photo-sized is allocated; at the model's size the limit does not apply.
  PhotoOptions small;
  small.max_output_pixels = 32767;
  EXPECT_EQ(kind_of([&] { infer_photo(model, photos_->file("room.png"), small); }, m), ErrorKind::InvalidArgument) << m;
  EXPECT_NE(m.find("256x128 (32768 pixels)"), std::string::npos) << m;
  EXPECT_NE(m.find("--output-size model"), std::string::npos) << m;
  small.max_output_pixels = 32768;
  EXPECT_EQ(infer_photo(model, photos_->file("room.png"), small).result.width, 256);
  small.max_output_pixels = 1;
  small.original_size = false;
  EXPECT_EQ(infer_photo(model, photos_->file("room.png"), small).result.width, 128);
}

// `pagc infer --max-output-pixels`: the image fails with that message (exit 1, the batch goes on),
// and nothing of it is written.
TEST_F(OutputFiles, TheCliRefusesAPhotoPastTheOutputLimit) {
  test::TempDir out("pagc_cli_out_");
  const test::CliRun r = test::run_pagc("infer " + test::shell_quote(tiny_model()) + " " +
                                        test::shell_quote(photos_->file("room.png")) + " -o " +
                                        test::shell_quote(out.path().string()) + " --max-output-pixels 32767");
  EXPECT_EQ(r.rc, 1) << r.err;
  ASSERT_EQ(r.err_lines.size(), 2u) << r.err;
  EXPECT_NE(r.err_lines[0].find("more than the output limit of 32767 pixels"), std::string::npos) << r.err_lines[0];
  EXPECT_TRUE(out.entries().empty()) << out.entries().size() << " files written";
}

}  // namespace
