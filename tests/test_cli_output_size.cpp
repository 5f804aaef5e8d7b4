// `pagc infer --output-size original|model` and `--vfov DEG`, the built binary as a child process
// (as tests/test_cli.cpp does) with the small golden model (128×64 input) on a rendered room
// photo (models/example, 512×256) and its central 90° band (512×128):
//   - original (default): every per-pixel file at 512×256, depth finite and > 0, D_f = w·D_b +
//     (1 − w)·D_p from the raw .npy files, valid 0/1, layout.json at 512×256, summary "output";
//     the depth agrees with the model-size run's once averaged back to 128×64;
//   - model: every per-pixel file at 128×64;
//   - --vfov 90, original: files at the band's own 512×128, all valid; the point cloud has no
//     point outside ±45° of elevation; summary "valid_band";
//   - --vfov 90, model: files at 128×64 with the padded rows invalid in every file (depth PNG 0,
//     .npy NaN, masks and w 0, valid 0) and the band's rows valid; no padded point in the cloud;
//   - errors: a non-2:1 image without --vfov, a --vfov that disagrees with the aspect, an image
//     taller than 2:1, --vfov out of range, a bad --output-size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "panorama/geometry/conventions.h"
#include "panorama/output/npy_writer.h"
#include "child_process.h"
#include "pagc_cli.h"
#include "read_file.h"
#include "temp_dir.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pagc;
using test::CliRun;
using test::read_file;
using test::run_pagc;
using test::shell_quote;

namespace {

constexpr int kModelW = 128, kModelH = 64;  // the golden tiny model's input
constexpr int kW = 512, kH = 256;          // the photo

std::string tiny_model() { return test::source_dir() + "/tests/data/golden_tiny/weights.safetensors"; }
std::string photo() { return test::source_dir() + "/models/example/synth-00990003.png"; }

struct TempDir : test::TempDir {
  TempDir() : test::TempDir("pagc_cli_size_") {}
};

// The points of a binary PLY written by point_cloud_ply.h (x, y, z float; r, g, b uchar).
std::vector<std::array<float, 3>> read_points(const std::string& p) {
  const std::string bytes = read_file(p);
  const size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos) << p;
  if (end == std::string::npos) return {};
  std::istringstream h(bytes.substr(0, end));
  int64_t n = -1;
  for (std::string line; std::getline(h, line);) {
    std::istringstream ls(line);
    std::string a, b, c;
    ls >> a >> b >> c;
    if (a == "element" && b == "vertex") n = std::stoll(c);
  }
  const size_t body = end + 11;
  EXPECT_EQ(bytes.size(), body + 15 * size_t(std::max<int64_t>(n, 0))) << p;
  std::vector<std::array<float, 3>> pts(std::max<int64_t>(n, 0));
  for (size_t i = 0; i < pts.size() && body + 15 * (i + 1) <= bytes.size(); ++i)
    std::memcpy(pts[i].data(), bytes.data() + body + 15 * i, 12);
  return pts;
}

nlohmann::json read_json(const std::string& p) { return nlohmann::json::parse(read_file(p)); }

// The four runs, shared by the tests (each costs a model load and an inference on lavapipe).
class CliOutputSize : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const cv::Mat full = cv::imread(photo(), cv::IMREAD_COLOR);
    ASSERT_EQ(full.size(), cv::Size(kW, kH)) << photo();
    // The central 90° of latitude: rows 64..191 of the 256 (square pixels: 512×128 is 90°).
    cv::imwrite(dir_->file("band.png"), full.rowRange(64, 192));
    const std::string base = "infer " + shell_quote(tiny_model()) + " ";
    const std::string band = shell_quote(dir_->file("band.png"));
    runs_ = new std::map<std::string, CliRun>;
    (*runs_)["original"] = run_pagc(base + shell_quote(photo()) + " -o " + shell_quote(dir_->file("original")) + " --save-raw");
    (*runs_)["model"] =
        run_pagc(base + shell_quote(photo()) + " -o " + shell_quote(dir_->file("model")) + " --save-raw --output-size model");
    (*runs_)["band"] = run_pagc(base + band + " -o " + shell_quote(dir_->file("band")) + " --save-raw --vfov 90");
    (*runs_)["band_model"] =
        run_pagc(base + band + " -o " + shell_quote(dir_->file("band_model")) + " --save-raw --vfov 90 --output-size model");
  }
  static void TearDownTestSuite() {
    delete runs_;
    delete dir_;
  }
  static std::string out(const std::string& run, const std::string& suffix) {
    const std::string stem = run.rfind("band", 0) == 0 ? "band" : "synth-00990003";
    return dir_->file(run + "/" + stem + suffix);
  }
  static void expect_ok(const std::string& run) {
    ASSERT_EQ((*runs_)[run].rc, 0) << run << ":\n" << (*runs_)[run].err;
  }
  // Every per-pixel file of a run at w×h.
  static void expect_sizes(const std::string& run, int w, int h) {
    for (const char* s : {".depth.png", ".depth_pred.png", ".preview.png", ".mask_bg.png", ".mask_ir.png", ".weight.png"})
      EXPECT_EQ(cv::imread(out(run, s), cv::IMREAD_UNCHANGED).size(), cv::Size(w, h)) << run << s;
    for (const char* s : {".depth.npy", ".depth_pred.npy", ".background.npy", ".valid.npy", ".weight.npy", ".prob_bg.npy",
                          ".prob_ir.npy"})
      EXPECT_EQ(output::read_npy_f32(out(run, s)).shape, (std::vector<int64_t>{h, w})) << run << s;
  }
  // min and max over the model-size run's D_p and D_b.
  static std::pair<float, float> model_depth_range() {
    float lo = INFINITY, hi = -INFINITY;
    for (const char* s : {".depth_pred.npy", ".background.npy"})
      for (float v : output::read_npy_f32(out("model", s)).values) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    return {lo, hi};
  }
  static TempDir* dir_;
  static std::map<std::string, CliRun>* runs_;
};
TempDir* CliOutputSize::dir_ = nullptr;
std::map<std::string, CliRun>* CliOutputSize::runs_ = nullptr;

// D_f = w·D_b + (1 − w)·D_p at every pixel where D_f is finite (float32 files: 1e-5 m + 1e-6 rel).
void expect_fusion_identity(const std::string& df, const std::string& dp, const std::string& db, const std::string& w) {
  const auto f = output::read_npy_f32(df), p = output::read_npy_f32(dp), b = output::read_npy_f32(db),
             ww = output::read_npy_f32(w);
  ASSERT_EQ(f.values.size(), p.values.size());
  int bad = 0;
  for (size_t i = 0; i < f.values.size(); ++i) {
    if (!std::isfinite(f.values[i])) continue;
    const double e = ww.values[i] * b.values[i] + (1.0 - ww.values[i]) * p.values[i];
    bad += std::abs(f.values[i] - e) > 1e-5 + 1e-6 * std::abs(e);
  }
  EXPECT_EQ(bad, 0) << df;
}

}  // namespace

TEST_F(CliOutputSize, OriginalSizeIsTheDefault) {
  expect_ok("original");
  expect_sizes("original", kW, kH);
  expect_ok("model");
  const auto d = output::read_npy_f32(out("original", ".depth.npy"));
  // Sane values: finite, and within the model-size run's range of D_p and D_b (the upsampled maps
  // are weighted means of model pixels and D_f a convex combination of them; 1e-5 m for float).
  // (The golden tiny model has seeded weights: its depths are not a room's, only consistent.)
  const auto [lo, hi] = model_depth_range();
  for (float v : d.values) ASSERT_TRUE(std::isfinite(v) && v >= lo - 1e-5 && v <= hi + 1e-5) << v;
  expect_fusion_identity(out("original", ".depth.npy"), out("original", ".depth_pred.npy"),
                         out("original", ".background.npy"), out("original", ".weight.npy"));
  for (float v : output::read_npy_f32(out("original", ".valid.npy")).values) ASSERT_TRUE(v == 0.0f || v == 1.0f);
  const auto lj = read_json(out("original", ".layout.json"));
  EXPECT_EQ(lj.at("width"), kW);
  EXPECT_EQ(lj.at("height"), kH);
  EXPECT_EQ(lj.at("columns").at("phi_ceil_rad").size(), size_t(kW));
  const auto sj = read_json(out("original", ".summary.json"));
  EXPECT_EQ(sj.at("output").at("size"), "original");
  EXPECT_EQ(sj.at("output").at("width"), kW);
  EXPECT_EQ(sj.at("output").at("height"), kH);
  EXPECT_NE(sj.at("output").at("depth").get<std::string>().find("edge-aware"), std::string::npos);
  EXPECT_EQ(sj.at("input").at("width"), kModelW);
  EXPECT_FALSE(sj.contains("valid_band"));
  // Point cloud at the default stride ceil(512/1024) = 1: one point per pixel of depth > 0.
  int64_t positive = 0;
  for (float v : d.values) positive += v > 0.0f;
  EXPECT_EQ(int64_t(read_points(out("original", ".points.ply")).size()), positive);
  EXPECT_EQ(cv::imread(out("original", ".layout.png")).size(), cv::Size(kW, kH));
}

TEST_F(CliOutputSize, ModelSizeAndTheTwoAgree) {
  expect_ok("model");
  expect_ok("original");
  expect_sizes("model", kModelW, kModelH);
  const auto sj = read_json(out("model", ".summary.json"));
  EXPECT_EQ(sj.at("output").at("size"), "model");
  EXPECT_EQ(read_json(out("model", ".layout.json")).at("width"), kModelW);
  // The original-size D_p averaged over each 4×4 block is the model's D_p: on smooth surfaces the
  // upsampling is bilinear (a 4×4 mean of it returns the value to ~the curvature, < 1 %), at
  // depth jumps a block mixes the two sides differently. Median relative difference ≤ 1 %, and
  // 90 % of the blocks within 5 %.
  const auto big = output::read_npy_f32(out("original", ".depth_pred.npy"));
  const auto small = output::read_npy_f32(out("model", ".depth_pred.npy"));
  std::vector<double> rel;
  for (int y = 0; y < kModelH; ++y)
    for (int x = 0; x < kModelW; ++x) {
      double s = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) s += big.values[size_t(4 * y + j) * kW + 4 * x + i];
      rel.push_back(std::abs(s / 16 - small.values[size_t(y) * kModelW + x]) / small.values[size_t(y) * kModelW + x]);
    }
  std::sort(rel.begin(), rel.end());
  std::printf("[cli-size] original vs model D_p (4x4 means): median %.4f, 90th percentile %.4f relative\n",
              rel[rel.size() / 2], rel[rel.size() * 9 / 10]);
  EXPECT_LE(rel[rel.size() / 2], 0.01);
  EXPECT_LE(rel[rel.size() * 9 / 10], 0.05);
}

TEST_F(CliOutputSize, PartialPanoramaAtItsOwnSize) {
  expect_ok("band");
  expect_sizes("band", kW, kH / 2);
  // No padding at the band's own size: every pixel finite.
  for (float v : output::read_npy_f32(out("band", ".depth.npy")).values) ASSERT_TRUE(std::isfinite(v));
  expect_fusion_identity(out("band", ".depth.npy"), out("band", ".depth_pred.npy"), out("band", ".background.npy"),
                         out("band", ".weight.npy"));
  const auto sj = read_json(out("band", ".summary.json"));
  const auto& vb = sj.at("valid_band");
  EXPECT_EQ(vb.at("vfov_deg"), 90.0);
  EXPECT_EQ(vb.at("canvas_rows"), (nlohmann::json{64, 192}));
  EXPECT_EQ(vb.at("output_rows"), (nlohmann::json{0, 128}));
  EXPECT_EQ(sj.at("output").at("height"), kH / 2);
  // Every point lies in the band: elevation within ±45° (the band's outer row centres are at
  // ±(45° − 0.35°); 1e-3 rad for float32 positions).
  const auto pts = read_points(out("band", ".points.ply"));
  int64_t positive = 0;
  for (float v : output::read_npy_f32(out("band", ".depth.npy")).values) positive += v > 0.0f;
  EXPECT_EQ(int64_t(pts.size()), positive);  // stride 1: one point per band pixel of depth > 0
  for (const auto& p : pts) {
    const double r = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
    ASSERT_LT(std::abs(std::asin(p[1] / r)), geometry::kPi / 4 + 1e-3);
  }
  // The 3D grid is the whole canvas: texture and layout rows refer to 512×256.
  EXPECT_EQ(cv::imread(out("band", ".texture.png")).size(), cv::Size(kW, kH));
  EXPECT_EQ(read_json(out("band", ".layout.json")).at("height"), kH);
}

TEST_F(CliOutputSize, PartialPanoramaAtModelSizeMarksThePadding) {
  expect_ok("band_model");
  expect_sizes("band_model", kModelW, kModelH);
  // Rows with |φ| ≥ 45° on the 64-row grid: 16 at the top, 16 at the bottom.
  const auto inside = [](int y) { return y >= 16 && y < 48; };
  const cv::Mat png = cv::imread(out("band_model", ".depth.png"), cv::IMREAD_UNCHANGED);
  const auto npy = output::read_npy_f32(out("band_model", ".depth.npy"));
  const auto pred = output::read_npy_f32(out("band_model", ".depth_pred.npy"));
  const auto bgd = output::read_npy_f32(out("band_model", ".background.npy"));
  std::vector<output::NpyArrayF32> zeros;
  for (const char* s : {".valid.npy", ".weight.npy", ".prob_bg.npy", ".prob_ir.npy"})
    zeros.push_back(output::read_npy_f32(out("band_model", s)));
  std::vector<cv::Mat> masks;
  for (const char* s : {".mask_bg.png", ".mask_ir.png", ".weight.png"})
    masks.push_back(cv::imread(out("band_model", s), cv::IMREAD_UNCHANGED));
  int64_t valid = 0;
  for (int y = 0; y < kModelH; ++y)
    for (int x = 0; x < kModelW; ++x) {
      const size_t i = size_t(y) * kModelW + x;
      if (inside(y)) {
        ASSERT_TRUE(std::isfinite(npy.values[i])) << y;
        if (npy.values[i] >= 0.0005f) ASSERT_GT(png.at<uint16_t>(y, x), 0);
        valid += npy.values[i] > 0.0f;  // what the point cloud keeps
        continue;
      }
      ASSERT_EQ(png.at<uint16_t>(y, x), 0) << "padded row " << y;
      ASSERT_TRUE(std::isnan(npy.values[i]) && std::isnan(pred.values[i]) && std::isnan(bgd.values[i])) << y;
      for (const auto& z : zeros) ASSERT_EQ(z.values[i], 0.0f) << y;
      for (const auto& m : masks) ASSERT_EQ(m.at<uint8_t>(y, x), 0) << y;
    }
  const auto sj = read_json(out("band_model", ".summary.json"));
  EXPECT_EQ(sj.at("valid_band").at("output_rows"), (nlohmann::json{16, 48}));
  const auto pts = read_points(out("band_model", ".points.ply"));
  EXPECT_EQ(int64_t(pts.size()), valid);  // stride 1: exactly the band's pixels of depth > 0
  for (const auto& p : pts) {
    const double r = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
    ASSERT_LT(std::abs(std::asin(p[1] / r)), geometry::kPi / 4 + 1e-3);
  }
}

TEST_F(CliOutputSize, BadInputsAreClearErrors) {
  TempDir dir;
  cv::imwrite(dir.file("tall.png"), cv::Mat(300, 512, CV_8UC3, cv::Scalar(90, 90, 90)));
  const std::string m = shell_quote(tiny_model()), band = shell_quote(dir_->file("band.png"));
  const std::string o = " -o " + shell_quote(dir.file("out"));
  // A failed image is exit 1 (some failed) with its one-line reason.
  CliRun r = run_pagc("infer " + m + " " + band + o);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("2:1"), std::string::npos) << r.err;
  r = run_pagc("infer " + m + " " + band + o + " --vfov 60");
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("--vfov: 60 degrees does not match image 512x128"), std::string::npos) << r.err;
  r = run_pagc("infer " + m + " " + shell_quote(dir.file("tall.png")) + o + " --vfov 90");
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("taller than 2:1"), std::string::npos) << r.err;
  // Flags out of range: usage errors (exit 2) before anything runs.
  for (const char* bad : {" --vfov 200", " --vfov 0", " --vfov -5", " --output-size huge"}) {
    r = run_pagc("infer " + m + " " + band + o + bad);
    EXPECT_EQ(r.rc, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(bad).substr(1, std::string(bad).find(' ', 1) - 1)), std::string::npos)
        << bad << ": " << r.err;
  }
}
