// The `pagc` command line end to end on the tiny golden model (64×128, all four decoders): the
// built binary ($PAGC_BINARY_DIR/bin/pagc) runs as a child process with its stdout and stderr in
// files. Every output file of `infer` is opened with an independent reader (OpenCV, the .npy
// reader, a PLY header parse, nlohmann::json) and checked for size, bit depth and fields; bad
// command lines and bad files give the documented exit codes with one-line errors; `eval` on a
// three-line list built here (GT depth written here from the CLI's own predictions, perturbed)
// gives the numbers metrics/ computes in this process. With the validation layer
// installed every child runs with PAGC_VALIDATION=1 and must report 0 errors and 0 warnings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "api/internal/pagc_internal.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/result_layout.h"
#include "metrics/depth_metrics.h"
#include "metrics/layout_metrics.h"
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
using test::shell_quote;

namespace {

constexpr int kH = 64, kW = 128;

std::string tiny_model() { return test::source_dir() + "/tests/data/golden_tiny/weights.safetensors"; }
std::string tiny_image() { return test::source_dir() + "/tests/data/golden_tiny/image.png"; }

bool validation_on() {
  const char* v = std::getenv("PAGC_VALIDATION");  // set by the test harness when the layer is installed
  return v && v[0] == '1';
}

struct TempDir : test::TempDir {
  TempDir() : test::TempDir("pagc_cli_") {}
};

// Runs `pagc <args>`; checks the validation report when the layer is on.
CliRun pagc_cli(const std::string& args) {
  CliRun r = test::run_pagc(args);
  for (const auto& [errors, warnings] : r.validation_reports) {
    EXPECT_EQ(errors, "0") << "validation errors in: pagc " << args << "\n" << r.err;
    EXPECT_EQ(warnings, "0") << "validation warnings in: pagc " << args << "\n" << r.err;
  }
  const bool reported = !r.validation_reports.empty();
  if (validation_on()) EXPECT_TRUE(reported) << "no validation report from: pagc " << args << "\n" << r.err;
  return r;
}

// A failing command: the documented code and exactly one "pagc: ..." line, no stack trace.
void expect_failure(const CliRun& r, int code, const std::string& needle, const std::string& what) {
  EXPECT_EQ(r.rc, code) << what << "\nstderr:\n" << r.err;
  ASSERT_EQ(r.err_lines.size(), 1u) << what << "\nstderr:\n" << r.err;
  EXPECT_EQ(r.err_lines[0].rfind("pagc: ", 0), 0u) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find(needle), std::string::npos) << what << ": '" << needle << "' not in " << r.err_lines[0];
}

nlohmann::json read_json(const std::string& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

// PLY header: vertex count, header bytes; checks the property list.
std::pair<int64_t, size_t> read_ply_header(const std::string& p) {
  const std::string bytes = read_file(p);
  const size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) return {-1, 0};
  std::istringstream h(bytes.substr(0, end));
  int64_t n = -1;
  std::vector<std::string> props;
  for (std::string line; std::getline(h, line);) {
    std::istringstream ls(line);
    std::string a, b, c, d;
    ls >> a >> b >> c >> d;
    if (a == "element" && b == "vertex") n = std::stoll(c);
    if (a == "property") props.push_back(b + " " + c);
    if (a == "format") EXPECT_EQ(b, "binary_little_endian");
  }
  EXPECT_EQ(props, (std::vector<std::string>{"float x", "float y", "float z", "uchar red", "uchar green",
                                             "uchar blue"}));
  EXPECT_EQ(bytes.size(), end + 11 + 15 * static_cast<size_t>(std::max<int64_t>(n, 0)));
  return {n, end + 11};
}

// CSV → rows of name → field (the CLI writes no quoted fields for these paths).
std::vector<std::map<std::string, std::string>> read_csv(const std::string& p) {
  std::istringstream in(read_file(p));
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (header.empty()) {
      header = f;
      continue;
    }
    EXPECT_EQ(f.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// The panoramas of the infer run: the golden image as it is, 16-bit grey and RGBA at twice its
// size, and a 3:1 image that needs --force-resize.
struct Inputs {
  std::vector<std::string> names = {"rgb8", "grey16", "rgba", "wide"};
  std::map<std::string, std::string> path;
  std::map<std::string, cv::Size> size;
};

Inputs make_inputs(const TempDir& dir) {
  Inputs in;
  const cv::Mat bgr = cv::imread(tiny_image(), cv::IMREAD_COLOR);
  cv::Mat big, grey, grey16, rgba, wide;
  cv::resize(bgr, big, cv::Size(2 * kW, 2 * kH), 0, 0, cv::INTER_CUBIC);
  cv::cvtColor(big, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey16, CV_16U, 257.0);
  cv::cvtColor(big, rgba, cv::COLOR_BGR2BGRA);
  cv::resize(bgr, wide, cv::Size(3 * kH, kH), 0, 0, cv::INTER_AREA);
  const std::map<std::string, cv::Mat> mats = {{"rgb8", bgr}, {"grey16", grey16}, {"rgba", rgba}, {"wide", wide}};
  for (const auto& [name, m] : mats) {
    in.path[name] = dir.file(name + ".png");
    in.size[name] = m.size();
    cv::imwrite(in.path[name], m);
  }
  return in;
}

Engine& engine() {
  static Engine e;  // validation follows $PAGC_VALIDATION, as in the children
  return e;
}

const std::vector<std::string> kFiles = {".depth.png",   ".depth.npy",   ".depth_pred.png", ".depth_pred.npy",
                                         ".preview.png",  ".points.ply",  ".texture.png",    ".mesh.ply",
                                         ".mesh.obj",     ".mesh.mtl",    ".layout.json",    ".layout.png",
                                         ".mask_bg.png",  ".mask_ir.png", ".weight.png",     ".summary.json"};
// Written only with a valid layout polygon and a defined h_c, h_u (summary "room" present).
const std::vector<std::string> kRoomFiles = {".room.obj", ".room.mtl"};

// A binary mesh PLY: vertex and face counts, and the file is exactly that long.
std::pair<int64_t, int64_t> read_mesh_ply_counts(const std::string& p) {
  const std::string bytes = read_file(p);
  const size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) return {-1, -1};
  std::istringstream h(bytes.substr(0, end));
  int64_t nv = -1, nf = -1;
  for (std::string line; std::getline(h, line);) {
    std::istringstream ls(line);
    std::string a, b, c;
    ls >> a >> b >> c;
    if (a == "element" && b == "vertex") nv = std::stoll(c);
    if (a == "element" && b == "face") nf = std::stoll(c);
  }
  EXPECT_EQ(bytes.size(), end + 11 + 15 * static_cast<size_t>(std::max<int64_t>(nv, 0)) +
                              13 * static_cast<size_t>(std::max<int64_t>(nf, 0)));
  return {nv, nf};
}

// OBJ: the mtllib line names the MTL beside it; counts of v and f lines.
std::pair<int64_t, int64_t> read_obj_counts(const std::string& p, const std::string& mtl) {
  std::istringstream in(read_file(p));
  int64_t nv = 0, nf = 0;
  bool mtllib = false;
  for (std::string line; std::getline(in, line);) {
    nv += line.rfind("v ", 0) == 0;
    nf += line.rfind("f ", 0) == 0;
    mtllib |= line == "mtllib " + fs::path(mtl).filename().string();
  }
  EXPECT_TRUE(mtllib) << p;
  EXPECT_NE(read_file(mtl).find("map_Kd "), std::string::npos) << mtl;
  return {nv, nf};
}

// One infer run over all four inputs, shared by the tests of this file (the model's first run
// in a process costs most of the time).
class Cli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    inputs_ = new Inputs(make_inputs(*dir_));
    std::string args = "infer " + shell_quote(tiny_model());
    for (const auto& n : inputs_->names) args += " " + shell_quote(inputs_->path[n]);
    args += " -o " + shell_quote(dir_->file("out")) + " --force-resize --progress --save-raw --output-size model";
    const auto t0 = std::chrono::steady_clock::now();
    infer_ = new CliRun(pagc_cli(args));
    infer_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    delete infer_;
    delete inputs_;
    delete dir_;
  }
  static std::string out(const std::string& name, const std::string& suffix) {
    return dir_->file("out/" + name + suffix);
  }
  static TempDir* dir_;
  static Inputs* inputs_;
  static CliRun* infer_;
  static double infer_seconds_;
};
TempDir* Cli::dir_ = nullptr;
Inputs* Cli::inputs_ = nullptr;
CliRun* Cli::infer_ = nullptr;
double Cli::infer_seconds_ = 0;

}  // namespace

TEST_F(Cli, HelpForEveryCommandAndBadCommandLinesExitTwo) {
  CliRun r = pagc_cli("--help");
  EXPECT_EQ(r.rc, 0);
  for (const char* s : {"infer", "eval", "profile", "info", "Exit codes:", "5  output not writable"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " not in\n" << r.out;
  const std::map<std::string, std::vector<std::string>> flags = {
      {"infer", {"--output", "--mode", "--device", "--force-resize", "--progress", "--camera-height", "--mesh-stride",
                 "--mask-zenith", "--mask-nadir", ".mesh.obj", ".room.obj", "y DOWN", "Exit codes:"}},
      {"eval", {"--csv", "--depth-scale", "--max-depth", "--mode", "camera_height=", "Exit codes:"}},
      {"profile", {"--runs", "--trace", "--warmup", "--mode", "Exit codes:"}},
      {"info", {"MODEL", "--device", "Exit codes:"}}};
  for (const auto& [cmd, want] : flags) {
    r = pagc_cli(cmd + " --help");
    EXPECT_EQ(r.rc, 0) << cmd;
    for (const auto& s : want) EXPECT_NE(r.out.find(s), std::string::npos) << cmd << ": " << s << " not in\n" << r.out;
  }
  const std::string m = shell_quote(tiny_model()), img = shell_quote(tiny_image());
  expect_failure(pagc_cli(""), 2, "subcommand", "no subcommand");
  expect_failure(pagc_cli("frobnicate"), 2, "frobnicate", "unknown subcommand");
  expect_failure(pagc_cli("infer " + m), 2, "IMAGE", "missing image");
  expect_failure(pagc_cli("infer " + m + " " + img + " --mode cubist"), 2, "cubist", "bad --mode");
  expect_failure(pagc_cli("infer " + m + " " + img + " --no-such-flag"), 2, "--no-such-flag", "unknown flag");
  expect_failure(pagc_cli("infer " + m + " " + img + " --ply-stride 0"), 2, "ply-stride", "bad stride");
  expect_failure(pagc_cli("infer " + m + " " + img + " --camera-height -1.5"), 2, "camera-height",
                 "negative camera height");
  expect_failure(pagc_cli("infer " + m + " " + img + " --mask-nadir 95"), 2, "mask-nadir", "mask past the pole");
  expect_failure(pagc_cli("profile " + m + " --runs 0"), 2, "runs", "zero runs");
  expect_failure(pagc_cli("profile " + m + " --runs many"), 2, "runs", "non-numeric runs");
  expect_failure(pagc_cli("eval " + m), 2, "LIST", "missing list");
  expect_failure(pagc_cli("eval " + m + " x.txt --depth-scale -3"), 2, "depth-scale", "negative scale");
}

TEST_F(Cli, BadFilesDevicesAndOutputsGiveTheirExitCodes) {
  TempDir dir;
  const std::string m = shell_quote(tiny_model()), img = shell_quote(tiny_image());
  expect_failure(pagc_cli("infer " + shell_quote(dir.file("none.safetensors")) + " " + img), 3, "none.safetensors",
                 "missing model");
  {
    std::ofstream(dir.file("junk.safetensors")) << "this is not a safetensors file";
    expect_failure(pagc_cli("info " + shell_quote(dir.file("junk.safetensors"))), 3, "junk.safetensors",
                   "junk model");
  }
  std::ofstream(dir.file("a_file")) << "x";
  expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("a_file/sub"))), 5, "a_file",
                 "output under a regular file");
  expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("out")) + " --device 99"), 4,
                 "99", "absent device");
  expect_failure(pagc_cli("profile " + m + " --image " + shell_quote(dir.file("none.png"))), 3, "none.png",
                 "missing profile image");
  {
    std::ofstream(dir.file("bad.txt")) << "# a comment\n\nonly_one_column.png\n";
    expect_failure(
        pagc_cli("eval " + m + " " + shell_quote(dir.file("bad.txt")) + " --csv " + shell_quote(dir.file("e.csv"))), 3,
        "bad.txt:3", "malformed list");
    std::ofstream(dir.file("empty.txt")) << "# nothing\n";
    expect_failure(pagc_cli("eval " + m + " " + shell_quote(dir.file("empty.txt"))), 3, "no entries", "empty list");
  }
  // A batch goes on past a failing image: the 3:1 image without --force-resize fails (exit 1),
  // the good one is still written completely.
  const Inputs in = make_inputs(dir);
  const CliRun r = pagc_cli("infer " + m + " " + shell_quote(in.path.at("wide")) + " " +
                            shell_quote(in.path.at("rgb8")) + " -o " + shell_quote(dir.file("batch")));
  EXPECT_EQ(r.rc, 1) << r.err;
  ASSERT_EQ(r.err_lines.size(), 2u) << r.err;  // the image's error, then the count
  EXPECT_NE(r.err_lines[0].find("wide.png"), std::string::npos) << r.err_lines[0];
  EXPECT_NE(r.err_lines[1].find("1 of 2 images failed"), std::string::npos) << r.err_lines[1];
  for (const auto& s : kFiles) EXPECT_TRUE(fs::is_regular_file(dir.file("batch/rgb8" + s))) << s;
  EXPECT_FALSE(fs::exists(dir.file("batch/wide.summary.json")));
}

TEST_F(Cli, InferWritesEveryFileAndEachOpens) {
  ASSERT_EQ(infer_->rc, 0) << infer_->err;
  std::printf("[cli] infer of 4 images (model load, first-use pipelines, writes): %.1f s\n", infer_seconds_);
  // --progress onto a file: one plain line per image, no carriage returns or escapes.
  EXPECT_EQ(infer_->err.find('\r'), std::string::npos);
  EXPECT_EQ(infer_->err.find('\033'), std::string::npos);
  for (int i = 1; i <= 4; ++i)
    EXPECT_NE(infer_->err.find("[" + std::to_string(i) + "/4]"), std::string::npos) << infer_->err;
  for (const auto& name : inputs_->names) {
    SCOPED_TRACE(name);
    for (const auto& s : kFiles) ASSERT_TRUE(fs::is_regular_file(out(name, s))) << s;
    // Depth PNGs: 16-bit, the grid's size, millimetres of the .npy metres (round half up, 0 invalid).
    for (const std::string kind : {".depth", ".depth_pred"}) {
      const cv::Mat png = cv::imread(out(name, kind + ".png"), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(png.type(), CV_16UC1);
      ASSERT_EQ(png.cols, kW);
      ASSERT_EQ(png.rows, kH);
      const auto npy = output::read_npy_f32(out(name, kind + ".npy"));
      ASSERT_EQ(npy.shape, (std::vector<int64_t>{kH, kW}));
      int mismatches = 0;
      for (int i = 0; i < kH * kW; ++i) {
        const float d = npy.values[i];
        ASSERT_TRUE(std::isfinite(d)) << i;
        const double want = d > 0 ? std::clamp(std::floor(double(d) * 1000.0 + 0.5), 1.0, 65535.0) : 0.0;
        mismatches += png.ptr<uint16_t>()[i] != want;
      }
      EXPECT_EQ(mismatches, 0) << kind;
    }
    for (const char* s : {".preview.png"}) {
      const cv::Mat p = cv::imread(out(name, s), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(p.type(), CV_8UC3) << s;
      EXPECT_EQ(p.size(), cv::Size(kW, kH)) << s;
    }
    for (const char* s : {".mask_bg.png", ".mask_ir.png", ".weight.png"}) {
      const cv::Mat p = cv::imread(out(name, s), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(p.type(), CV_8UC1) << s;
      EXPECT_EQ(p.size(), cv::Size(kW, kH)) << s;
    }
    const cv::Mat overlay = cv::imread(out(name, ".layout.png"), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(overlay.type(), CV_8UC3);
    EXPECT_EQ(overlay.size(), inputs_->size.at(name));  // drawn on the image as given
    // PLY: one vertex per valid pixel of D_f (stride 1).
    const auto fused = output::read_npy_f32(out(name, ".depth.npy"));
    int64_t valid = 0;
    for (float d : fused.values) valid += std::isfinite(d) && d > 0;
    EXPECT_EQ(read_ply_header(out(name, ".points.ply")).first, valid);
    // --save-raw: the fusion inputs as float32; D_f = w·D_b + (1 − w)·D_p where D_b is valid
    // (|error| ≤ 1e-5 m + 1e-6 relative: the kernel's float arithmetic vs this double one).
    {
      const auto pred = output::read_npy_f32(out(name, ".depth_pred.npy"));
      const auto bgd = output::read_npy_f32(out(name, ".background.npy"));
      const auto val = output::read_npy_f32(out(name, ".valid.npy"));
      const auto w = output::read_npy_f32(out(name, ".weight.npy"));
      const auto pb = output::read_npy_f32(out(name, ".prob_bg.npy"));
      const auto pi = output::read_npy_f32(out(name, ".prob_ir.npy"));
      for (const auto* a : {&bgd, &val, &w, &pb, &pi}) ASSERT_EQ(a->shape, (std::vector<int64_t>{kH, kW}));
      int bad = 0, valid_pixels = 0;
      for (int i = 0; i < kH * kW; ++i) {
        bad += !(val.values[i] == 0.0f || val.values[i] == 1.0f);
        bad += !(w.values[i] >= 0.0f && w.values[i] <= 1.0f && pb.values[i] >= 0.0f && pb.values[i] <= 1.0f &&
                 pi.values[i] >= 0.0f && pi.values[i] <= 1.0f);
        if (val.values[i] == 0.0f) {
          bad += w.values[i] != 0.0f;  // FMG: no weight where D_b is undefined
          continue;
        }
        ++valid_pixels;
        const double want = double(w.values[i]) * bgd.values[i] + (1.0 - w.values[i]) * pred.values[i];
        bad += std::abs(fused.values[i] - want) > 1e-5 + 1e-6 * std::abs(want);
      }
      EXPECT_EQ(bad, 0);
      EXPECT_GT(valid_pixels, 0);
    }
    // Layout JSON.
    const auto lj = read_json(out(name, ".layout.json"));
    EXPECT_EQ(lj.at("format"), "pagc-layout/1");
    EXPECT_EQ(lj.at("width"), kW);
    EXPECT_EQ(lj.at("height"), kH);
    for (const char* k : {"phi_ceil_rad", "phi_floor_rad", "ceil_row", "floor_row", "corner_prob"})
      EXPECT_EQ(lj.at("columns").at(k).size(), static_cast<size_t>(kW)) << k;
    ASSERT_TRUE(lj.contains("decode"));
    if (lj["decode"].at("valid").get<bool>()) {
      EXPECT_TRUE(lj.contains("uv"));
      EXPECT_EQ(lj.at("uv").size(), 2 * lj["decode"].at("corners").size());
    }
    // Summary.
    const auto sj = read_json(out(name, ".summary.json"));
    EXPECT_EQ(sj.at("format"), "pagc-summary/1");
    EXPECT_EQ(sj.at("image").at("width"), inputs_->size.at(name).width);
    EXPECT_EQ(sj.at("image").at("height"), inputs_->size.at(name).height);
    EXPECT_EQ(sj.at("input").at("width"), kW);
    EXPECT_EQ(sj.at("input").at("height"), kH);
    EXPECT_FALSE(sj.at("device").get<std::string>().empty());
    for (const char* k : {"value", "pose", "source"}) EXPECT_TRUE(sj.at("camera_height_m").contains(k)) << k;
    EXPECT_TRUE(sj.at("ceiling_distance_m").contains("value"));
    EXPECT_EQ(sj.at("layout").at("mode"), "raw");
    EXPECT_EQ(sj.at("layout").at("corner_threshold"), 0.05);  // HorizonNet's min_v
    EXPECT_EQ(sj.at("layout").at("corner_threshold_source"), "default");
    EXPECT_EQ(sj.at("fusion").at("weight_max"), 1.0);  // the tiny model has no pagc.calibration
    EXPECT_EQ(sj.at("fusion").at("weight_max_source"), "default");
    for (const char* k : {"decode", "preprocess", "gpu", "write", "total"})
      EXPECT_TRUE(sj.at("timings_ms").contains(k)) << k;
    // Meshes: the PLY is exactly its counts long, the OBJ has the same vertices and faces, and
    // the texture is the image as given.
    const auto [mesh_v, mesh_f] = read_mesh_ply_counts(out(name, ".mesh.ply"));
    EXPECT_GT(mesh_v, 0);
    EXPECT_EQ(read_obj_counts(out(name, ".mesh.obj"), out(name, ".mesh.mtl")), std::make_pair(mesh_v, mesh_f));
    EXPECT_EQ(cv::imread(out(name, ".texture.png"), cv::IMREAD_UNCHANGED).size(), inputs_->size.at(name));
    const bool room = sj.contains("room");
    for (const auto& f : kRoomFiles) EXPECT_EQ(fs::is_regular_file(out(name, f)), room) << f;
    if (room) {
      EXPECT_GT(read_obj_counts(out(name, ".room.obj"), out(name, ".room.mtl")).second, 0);
      EXPECT_EQ(sj["room"].at("floor_corners_m").size(), sj["room"].at("wall_lengths_m").size());
      EXPECT_NEAR(sj["room"].at("camera_height_m").get<double>(), sj.at("camera_height_m").at("value").get<double>(),
                  1e-12);  // no --camera-height: the network's scale
    }
    EXPECT_EQ(sj.at("metric_scale").at("factor"), 1.0);
    // Every file but the summary itself, plus the five --save-raw arrays.
    EXPECT_EQ(sj.at("outputs").size(), kFiles.size() - 1 + 5 + (room ? kRoomFiles.size() : 0));
    for (const auto& [kind, path] : sj.at("outputs").items()) EXPECT_TRUE(fs::is_regular_file(path.get<std::string>())) << kind;
    const bool warned_stretch = sj.contains("warnings") && sj["warnings"].dump().find("not 2:1") != std::string::npos;
    EXPECT_EQ(warned_stretch, name == "wide");
  }
}

// --layout-shape cuboid: the decoding keeps the four strongest peaks (a valid layout has 4
// corners, decode.cuboid set); general is the default; summary.json names the shape; anything
// else is a usage error.
TEST_F(Cli, LayoutShapeChoosesTheDecodedPolygon) {
  TempDir dir;
  const std::string m = shell_quote(tiny_model()), img = shell_quote(inputs_->path.at("rgb8"));
  for (const std::string shape : {"", "general", "cuboid"}) {
    SCOPED_TRACE(shape);
    const std::string o = dir.file("s_" + shape);
    const CliRun r = pagc_cli("infer " + m + " " + img + " -o " + shell_quote(o) + " --output-size model" +
                              (shape.empty() ? "" : " --layout-shape " + shape));
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto sj = read_json(o + "/rgb8.summary.json");
    EXPECT_EQ(sj.at("layout").at("shape"), shape == "cuboid" ? "cuboid" : "general");
    const auto dec = read_json(o + "/rgb8.layout.json").at("decode");
    if (shape == "cuboid") {
      EXPECT_TRUE(dec.at("cuboid").get<bool>());
      if (dec.at("valid").get<bool>()) EXPECT_EQ(dec.at("corners").size(), 4u);
    }
  }
  expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("bad")) + " --layout-shape round"),
                 2, "layout-shape", "unknown shape");
}

// --corner-threshold P: every decoded corner peak has a probability above P (unless the decoding
// fell back to the cuboid, which takes the top 4 peaks whatever their height, as HorizonNet's
// force_cuboid does), summary.json says which threshold was used; out of [0, 1) is a usage error.
TEST_F(Cli, CornerThresholdDecidesWhichPeaksAreCorners) {
  TempDir dir;
  const std::string m = shell_quote(tiny_model()), img = shell_quote(inputs_->path.at("rgb8"));
  for (double t : {0.0, 0.3, 0.99}) {
    SCOPED_TRACE(t);
    const std::string o = dir.file("t" + std::to_string(int(t * 100)));
    const CliRun r = pagc_cli("infer " + m + " " + img + " -o " + shell_quote(o) + " --output-size model --corner-threshold " +
                              std::to_string(t));
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto sj = read_json(o + "/rgb8.summary.json");
    EXPECT_DOUBLE_EQ(sj.at("layout").at("corner_threshold").get<double>(), t);
    EXPECT_EQ(sj.at("layout").at("corner_threshold_source"), "option");
    const auto lj = read_json(o + "/rgb8.layout.json");
    const auto& prob = lj.at("columns").at("corner_prob");
    const auto& dec = lj.at("decode");
    if (dec.at("cuboid").get<bool>()) continue;
    ASSERT_FALSE(dec.at("peaks").empty());
    for (const auto& p : dec.at("peaks")) EXPECT_GT(prob.at(p.get<int>()).get<double>(), t) << "peak " << p;
  }
  expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("bad")) + " --corner-threshold 1.5"),
                 2, "corner-threshold", "threshold above 1");
  expect_failure(pagc_cli("eval " + m + " x.txt --corner-threshold -0.1"), 2, "corner-threshold", "negative threshold");
  // --fusion-weight-max (test_model_calibration covers what it does): refused outside (0, 1].
  for (const char* bad : {"0", "1.01", "nan", "x"})
    expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("bad")) + " --fusion-weight-max " + bad),
                   2, "fusion-weight-max", bad);
  expect_failure(pagc_cli("eval " + m + " x.txt --fusion-weight-max -0.5"), 2, "fusion-weight-max", "negative");
}

// --corner-window F: a decoded corner peak is the maximum of a window of r = round(F·W/2) columns
// around it (HorizonNet's maximum_filter of size r, from −⌊r/2⌋ to r − ⌊r/2⌋ − 1), so two peaks of
// different height are more than min(⌊r/2⌋, r − ⌊r/2⌋ − 1) columns apart around the panorama;
// summary.json says the window and the yaw mode (estimate by default, --layout-yaw none); out of
// (0, 0.5] is a usage error.
TEST_F(Cli, CornerWindowSeparatesThePeaksAndTheSummarySaysTheDecoding) {
  TempDir dir;
  const std::string m = shell_quote(tiny_model()), img = shell_quote(inputs_->path.at("rgb8"));
  for (double f : {0.01, 0.05, 0.25}) {
    SCOPED_TRACE(f);
    const std::string o = dir.file("w" + std::to_string(int(f * 100)));
    const std::string yaw = f == 0.25 ? " --layout-yaw none" : "";
    const CliRun r = pagc_cli("infer " + m + " " + img + " -o " + shell_quote(o) + " --output-size model --corner-threshold 0 " +
                              "--corner-window " + std::to_string(f) + yaw);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto layout = read_json(o + "/rgb8.summary.json").at("layout");
    EXPECT_DOUBLE_EQ(layout.at("corner_window").get<double>(), f);
    EXPECT_EQ(layout.at("yaw"), f == 0.25 ? "none" : "estimate");
    const auto lj = read_json(o + "/rgb8.layout.json");
    const int width = static_cast<int>(lj.at("columns").at("corner_prob").size());
    const int win = std::max(1, static_cast<int>(std::lround(f * width / 2.0)));
    const int apart = std::min(win / 2, win - win / 2 - 1);
    const auto& prob = lj.at("columns").at("corner_prob");
    const auto& dec = lj.at("decode");
    if (dec.at("cuboid").get<bool>()) continue;  // the cuboid fallback takes the top 4 peaks
    const auto& peaks = dec.at("peaks");
    ASSERT_GE(peaks.size(), 2u);
    for (size_t a = 0; a < peaks.size(); ++a)
      for (size_t b = a + 1; b < peaks.size(); ++b) {
        const int pa = peaks[a].get<int>(), pb = peaks[b].get<int>(), d = std::abs(pa - pb);
        if (prob.at(pa) == prob.at(pb)) continue;  // a tie keeps both
        EXPECT_GT(std::min(d, width - d), apart) << "peaks " << pa << " and " << pb << ", window " << win;
      }
  }
  for (const char* bad : {"0", "0.6", "-0.1", "x"})
    expect_failure(pagc_cli("infer " + m + " " + img + " -o " + shell_quote(dir.file("bad")) + " --corner-window " + bad),
                   2, "corner-window", bad);
  expect_failure(pagc_cli("eval " + m + " x.txt --corner-window 1"), 2, "corner-window", "above 0.5");
}

// --camera-height M: depth.npy is the unscaled run's times factor = M / h_c (within 1e-6
// relative: one float rounding), the summary keeps the estimate beside M, the room numbers and
// the point cloud are in the new scale.
TEST_F(Cli, CameraHeightRescalesEveryMetricOutput) {
  ASSERT_EQ(infer_->rc, 0) << infer_->err;
  TempDir dir;
  const CliRun r = pagc_cli("infer " + shell_quote(tiny_model()) + " " + shell_quote(inputs_->path.at("rgb8")) +
                            " -o " + shell_quote(dir.file("scaled")) + " --camera-height 2.0");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto base = read_json(out("rgb8", ".summary.json"));
  const auto sj = read_json(dir.file("scaled/rgb8.summary.json"));
  const double h_est = base.at("camera_height_m").at("value").get<double>();
  const auto& ms = sj.at("metric_scale");
  EXPECT_EQ(ms.at("camera_height_given_m"), 2.0);
  EXPECT_DOUBLE_EQ(ms.at("camera_height_estimated_m").get<double>(), h_est);
  const double factor = ms.at("factor").get<double>();
  EXPECT_NEAR(factor, 2.0 / h_est, 1e-12 * factor);
  EXPECT_DOUBLE_EQ(sj.at("camera_height_m").at("value").get<double>(), h_est);  // the estimate, as reported
  for (const std::string kind : {".depth.npy", ".depth_pred.npy"}) {
    const auto a = output::read_npy_f32(out("rgb8", kind)), b = output::read_npy_f32(dir.file("scaled/rgb8" + kind));
    ASSERT_EQ(a.values.size(), b.values.size());
    int bad = 0;
    for (size_t i = 0; i < a.values.size(); ++i) {
      const double want = factor * a.values[i];
      bad += std::abs(b.values[i] - want) > 1e-6 * std::abs(want);
    }
    EXPECT_EQ(bad, 0) << kind;
  }
  if (sj.contains("room")) {
    EXPECT_NEAR(sj["room"].at("camera_height_m").get<double>(), 2.0, 1e-12);
    EXPECT_NEAR(sj["room"].at("floor_area_m2").get<double>(),
                base.at("room").at("floor_area_m2").get<double>() * factor * factor, 1e-9 * factor * factor);
  }
  // Point cloud: same count, every coordinate scaled.
  const auto [n0, h0] = read_ply_header(out("rgb8", ".points.ply"));
  const auto [n1, h1] = read_ply_header(dir.file("scaled/rgb8.points.ply"));
  ASSERT_EQ(n0, n1);
  const std::string p0 = read_file(out("rgb8", ".points.ply")), p1 = read_file(dir.file("scaled/rgb8.points.ply"));
  int bad = 0;
  for (int64_t i = 0; i < n0; ++i)
    for (int c = 0; c < 3; ++c) {
      float a, b;
      std::memcpy(&a, p0.data() + h0 + 15 * i + 4 * c, 4);
      std::memcpy(&b, p1.data() + h1 + 15 * i + 4 * c, 4);
      bad += std::abs(b - factor * a) > 1e-6 * std::abs(factor * a) + 1e-7;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Cli, ProfilePrintsGroupedTimesAndWritesAChromeTrace) {
  TempDir dir;
  const CliRun r = pagc_cli("profile " + shell_quote(tiny_model()) + " --runs 2 --warmup 1 --mode manhattan --trace " +
                             shell_quote(dir.file("t/trace.json")));
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* s : {"by op", "by network stage", "by sub-stage", "GFLOP/s", "GB/s", "| gemm", "trace:"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " not in\n" << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("sum of the (\\d+) dispatch intervals ([0-9.]+) ms"))) << r.out;
  const size_t dispatches = std::stoul(m[1]);
  EXPECT_GT(std::stod(m[2]), 0.0);
  const auto trace = read_json(dir.file("t/trace.json"));
  std::vector<nlohmann::json> slices;  // the dispatches; barriers, counters and track names are other phases
  for (const auto& e : trace.at("traceEvents"))
    if (e.at("ph") == "X") slices.push_back(e);
  ASSERT_EQ(slices.size(), dispatches);
  EXPECT_EQ(trace.at("otherData").at("profile").at("dispatches").size(), dispatches);
  double last_end = 0;
  for (const auto& e : slices) {
    EXPECT_GE(e.at("dur").get<double>(), 0.0);
    EXPECT_GE(e.at("ts").get<double>() + 1e-3, last_end - 1e-3);  // in submission order, no overlap
    last_end = e["ts"].get<double>() + e["dur"].get<double>();
    EXPECT_FALSE(e.at("name").get<std::string>().empty());
  }
}

TEST_F(Cli, InfoListsDevicesAndDescribesTheModel) {
  CliRun r = pagc_cli("info");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("Vulkan device(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("selected: ["), std::string::npos) << r.out;
  r = pagc_cli("info " + shell_quote(tiny_model()));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("decoders: depth, region, layout, pose"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("input: 128x64"), std::string::npos) << r.out;
  // The numbers the API gives in this process.
  Model model(engine(), tiny_model());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("parameters: (\\d+)"))) << r.out;
  EXPECT_EQ(std::stoull(m[1]), model.parameters());
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("FLOPs per inference: ([0-9.]+) GFLOP"))) << r.out;
  EXPECT_NEAR(std::stod(m[1]), model.flops() * 1e-9, 0.0005 + 1e-9);
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("peak device memory: ([0-9.]+) MiB"))) << r.out;
  EXPECT_NEAR(std::stod(m[1]), model.device_bytes() / 1048576.0, 0.005);
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("file: ([0-9.]+) MiB"))) << r.out;
  EXPECT_NEAR(std::stod(m[1]), fs::file_size(tiny_model()) / 1048576.0, 0.005);
}

// --precision: the storage type `pagc info` reports (selected line, device memory split), and
// half the bytes of weights and activations in fp16 (both are element counts × 2 or × 4, plus
// alignment: between 0.45 and 0.55 of fp32's); fp16 where the device (here: the vulkan-min
// profile) has no 16-bit storage is a device error naming what is missing; a bad name exit 2.
TEST_F(Cli, PrecisionOptionHalvesDeviceMemory) {
  std::map<std::string, std::array<double, 2>> mib;  // weights, activations
  for (const char* p : {"fp32", "fp16"}) {
    const CliRun r = pagc_cli(std::string("info --precision ") + p + " " + shell_quote(tiny_model()));
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("; precision ") + p), std::string::npos) << r.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, std::regex("weights ([0-9.]+) MiB \\+ planned activations ([0-9.]+) MiB \\(" +
                                                        std::string(p) + " storage")))
        << r.out;
    mib[p] = {std::stod(m[1]), std::stod(m[2])};
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(mib["fp16"][i], 0.45 * mib["fp32"][i]) << i;
    EXPECT_LT(mib["fp16"][i], 0.55 * mib["fp32"][i]) << i;
  }
  expect_failure(test::run_pagc("info --precision fp16", "PAGC_DEVICE_LIMITS=vulkan-min"), 4,
                 "precision fp16 needs storageBuffer16BitAccess", "fp16 without 16-bit storage");
  const CliRun bad = pagc_cli("info --precision fp64");
  EXPECT_EQ(bad.rc, 2) << bad.err;
  EXPECT_NE(bad.err.find("fp64"), std::string::npos) << bad.err;
}

// `pagc info` prints the limits the engine uses: the driver's, or a PAGC_DEVICE_LIMITS profile's
// (docs/PORTABILITY.md), and names the profile; an unknown profile is a device error (exit 4).
TEST_F(Cli, InfoShowsTheEffectiveLimitsProfile) {
  CliRun r = pagc_cli("info");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("limits profile: none (the driver's own limits)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("quirks: "), std::string::npos) << r.out;
  r = test::run_pagc("info", "PAGC_DEVICE_LIMITS=vulkan-min");
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* s : {"limits profile: vulkan-min (PAGC_DEVICE_LIMITS)", "max workgroup 128 invocations (size 128 x 128 x 64)",
                        "shared memory 16 KiB", "texel buffer 65536 elements", "offset alignment storage 256 B / texel 256 B",
                        "fp16 no, int8 no, 16-bit storage no, 8-bit storage no; push descriptors no"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " not in:\n" << r.out;
  expect_failure(test::run_pagc("info", "PAGC_DEVICE_LIMITS=mali"), 4,
                 "unknown device limits profile 'mali' (PAGC_DEVICE_LIMITS): expected none or vulkan-min, mali-g57, adreno-610",
                 "bad profile");
}

// GT depth written here from the CLI's own D_p (so the metrics are neither 0 nor saturated):
// D_p·(1 + 0.15·u), u uniform in [−1, 1], a band of invalid pixels (0) and some beyond 10 m
// (outside the mask). Three lines: 16-bit PNG at the default scale 1000 with a HorizonNet
// corner layout and a GT camera height; 16-bit PNG at twice the grid size, scale 4000; float32
// .npy in metres with a HorizonNet JSON layout. Expected values: metrics/ called here on
// the CLI's .npy predictions and the GT as the CLI reads it (value/scale in double, to float32).
// Tolerance: 1e-6 relative + 1e-9 (the CSV has 10 significant digits; the inference is the same
// deterministic computation in both processes); layout IoU 1e-5 absolute (the corners come from
// the layout JSON's float32 values here, doubles in the CLI).
TEST_F(Cli, EvalMatchesMetricsComputedInProcess) {
  ASSERT_EQ(infer_->rc, 0) << infer_->err;
  TempDir dir;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto noisy_gt = [&](const std::vector<float>& dp) {
    std::vector<double> g(dp.size());
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const size_t i = size_t(y) * kW + x;
        g[i] = dp[i] * (1.0 + 0.15 * u(rng));
        if (y < 4) g[i] = 0;                      // invalid band (e.g. the tripod)
        if (x % 17 == 3 && y % 5 == 0) g[i] = 12;  // beyond max_depth
      }
    return g;
  };
  struct Line {
    std::string image, gt;
    double scale = 1000;  // what the CLI divides by
    std::vector<float> gt_m, dp, df;
    std::string layout;
    std::optional<double> h_gt;
  };
  std::vector<Line> lines(3);
  lines[0].image = "rgb8";
  lines[1].image = "rgba";
  lines[2].image = "grey16";
  for (auto& l : lines) {
    l.dp = output::read_npy_f32(out(l.image, ".depth_pred.npy")).values;
    l.df = output::read_npy_f32(out(l.image, ".depth.npy")).values;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  {  // line 1: mm PNG, default scale
    const auto g = noisy_gt(lines[0].dp);
    cv::Mat png(kH, kW, CV_16UC1);
    for (size_t i = 0; i < g.size(); ++i) png.ptr<uint16_t>()[i] = static_cast<uint16_t>(std::lround(g[i] * 1000));
    lines[0].gt = dir.file("gt1.png");
    cv::imwrite(lines[0].gt, png);
    for (size_t i = 0; i < g.size(); ++i) {
      const uint16_t v = png.ptr<uint16_t>()[i];
      lines[0].gt_m.push_back(v > 0 ? static_cast<float>(v / 1000.0) : nan);
    }
  }
  {  // line 2: scale 4000, at twice the grid (every GT pixel a 2×2 block, so nearest picks it)
    const auto g = noisy_gt(lines[1].dp);
    cv::Mat png(2 * kH, 2 * kW, CV_16UC1);
    for (int y = 0; y < 2 * kH; ++y)
      for (int x = 0; x < 2 * kW; ++x)
        png.at<uint16_t>(y, x) = static_cast<uint16_t>(std::min(65535L, std::lround(g[size_t(y / 2) * kW + x / 2] * 4000)));
    lines[1].gt = dir.file("gt2.png");
    lines[1].scale = 4000;
    cv::imwrite(lines[1].gt, png);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const uint16_t v = png.at<uint16_t>(2 * y, 2 * x);
        lines[1].gt_m.push_back(v > 0 ? static_cast<float>(v / 4000.0) : nan);
      }
  }
  {  // line 3: float32 metres
    const auto g = noisy_gt(lines[2].dp);
    std::vector<float> f(g.begin(), g.end());
    lines[2].gt = dir.file("gt3.npy");
    output::write_npy_f32(lines[2].gt, f, kW, kH);
    for (float v : f) lines[2].gt_m.push_back(std::isfinite(v) && v > 0 ? v : nan);
  }
  // GT layouts: a 4 m × 5 m box seen from off-centre (line 1, corner text at the image's
  // 128×64 pixels) and an L-shaped room (line 3, HorizonNet uv JSON).
  const geometry::FloorPlan box = {{-1.5, -2.0}, {2.5, -2.0}, {2.5, 3.0}, {-1.5, 3.0}};
  const geometry::FloorPlan ell = {{-2, -2}, {3, -2}, {3, 1}, {0.5, 1}, {0.5, 3}, {-2, 3}};
  const geometry::CornerLayout gt_box = geometry::corners_from_floor_plan(box, 1.5, 1.2, kW, kH);
  const geometry::CornerLayout gt_ell = geometry::corners_from_floor_plan(ell, 1.6, 1.1, kW, kH);
  {
    std::ofstream f(dir.file("box_cor.txt"));
    f.precision(17);
    for (const auto& p : geometry::to_cor_id(gt_box)) f << p.x() << " " << p.y() << "\n";
    lines[0].layout = "box_cor.txt";
    lines[0].h_gt = 1.5;
    std::ofstream(dir.file("ell.json")) << geometry::to_uv_json(gt_ell, 50, -60).dump();
    lines[2].layout = "ell.json";
  }
  {
    std::ofstream f(dir.file("list.txt"));
    f << "# image depth [depth_scale] [layout] [camera_height=]\n";
    f << inputs_->path["rgb8"] << " gt1.png box_cor.txt camera_height=1.5\n";
    f << inputs_->path["rgba"] << "\tgt2.png 4000\n\n";
    f << inputs_->path["grey16"] << " gt3.npy ell.json\n";
  }
  const CliRun r = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("list.txt")) + " --csv " +
                            shell_quote(dir.file("res/eval.csv")) + " --progress");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = read_csv(dir.file("res/eval.csv"));
  ASSERT_EQ(rows.size(), 3u);

  const auto near = [](const std::string& field, double want, const std::string& what) {
    ASSERT_FALSE(field.empty()) << what;
    const double got = std::stod(field);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << what;
      return;
    }
    EXPECT_NEAR(got, want, 1e-6 * std::abs(want) + 1e-9) << what;
  };
  metrics::DepthMetricsAccumulator acc_dp;
  for (size_t k = 0; k < 3; ++k) {
    const Line& l = lines[k];
    const auto& row = rows[k];
    SCOPED_TRACE("line " + std::to_string(k + 1));
    EXPECT_EQ(row.at("status"), "ok");
    const size_t n = l.gt_m.size();
    ASSERT_EQ(n, size_t(kW * kH));
    std::vector<uint8_t> mask(n);
    for (size_t i = 0; i < n; ++i) mask[i] = std::isfinite(l.gt_m[i]) && l.gt_m[i] > 0 && l.gt_m[i] <= 10;
    const std::vector<std::pair<std::string, const std::vector<float>*>> maps = {{"dp", &l.dp}, {"df", &l.df}};
    for (const auto& [prefix, pred] : maps) {
      const auto s = metrics::depth_metrics(pred->data(), l.gt_m.data(), nullptr, n);
      const auto c = metrics::panoformer_compat_metrics(pred->data(), l.gt_m.data(), mask.data(), n);
      if (prefix == "dp") {
        EXPECT_EQ(std::stoul(row.at("valid_pixels")), s.count);
        EXPECT_GT(s.count, n / 2);
        EXPECT_LT(s.count, n - 4 * kW + 1);
        acc_dp.add(s);
      }
      near(row.at(prefix + "_mae"), s.mae, prefix + " mae");
      near(row.at(prefix + "_abs_rel"), s.abs_rel, prefix + " abs_rel");
      near(row.at(prefix + "_sq_rel"), s.sq_rel, prefix + " sq_rel");
      near(row.at(prefix + "_rmse"), s.rmse, prefix + " rmse");
      near(row.at(prefix + "_rmse_log10"), s.rmse_log10, prefix + " rmse_log10");
      near(row.at(prefix + "_log10"), s.log10, prefix + " log10");
      near(row.at(prefix + "_delta1"), s.delta1, prefix + " delta1");
      near(row.at(prefix + "_delta2"), s.delta2, prefix + " delta2");
      near(row.at(prefix + "_delta3"), s.delta3, prefix + " delta3");
      near(row.at(prefix + "_compat_mae"), c.abs_, prefix + " compat abs_");
      near(row.at(prefix + "_compat_abs_rel"), c.mae, prefix + " compat 'mae'");
      near(row.at(prefix + "_compat_sq_rel"), c.mre, prefix + " compat 'mre'");
      near(row.at(prefix + "_compat_rmse"), c.rmse, prefix + " compat rmse");
      near(row.at(prefix + "_compat_rmse_log"), c.rmse_log, prefix + " compat rmse_log");
      near(row.at(prefix + "_compat_delta1"), c.a1, prefix + " compat a1");
    }
    // Layout: the CLI's decoded corners (from its layout JSON) against the GT.
    if (!l.layout.empty()) {
      const auto lj = read_json(out(l.image, ".layout.json"));
      geometry::CornerLayout dt;
      dt.width = kW;
      dt.height = kH;
      if (lj.at("decode").at("valid").get<bool>())
        for (const auto& c : lj["decode"]["corners"])
          dt.corners.push_back({c[0].get<double>(), c[1].get<double>(), c[2].get<double>()});
      const auto want = metrics::evaluate_layout(dt, k == 0 ? gt_box : gt_ell);
      ASSERT_TRUE(want.gt_valid);
      EXPECT_NEAR(std::stod(row.at("layout_iou2d")), want.iou2d, 1e-5);
      EXPECT_NEAR(std::stod(row.at("layout_iou3d")), want.iou3d, 1e-5);
    } else {
      EXPECT_EQ(row.at("layout_iou2d"), "");
    }
    const auto sj = read_json(out(l.image, ".summary.json"));
    const double h_c = sj.at("camera_height_m").at("value").get<double>();
    near(row.at("camera_height"), h_c, "camera height");
    if (l.h_gt) {
      near(row.at("camera_height_gt"), *l.h_gt, "gt camera height");
      near(row.at("camera_height_abs_error"), std::abs(h_c - *l.h_gt), "camera height error");
    } else {
      EXPECT_EQ(row.at("camera_height_abs_error"), "");
    }
  }
  // The on-screen table's mean D_p AbsRel (4 decimals).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("\\| D_p standard +\\| 3 \\| ([0-9.]+) \\| ([0-9.]+) \\|"))) << r.out;
  EXPECT_NEAR(std::stod(m[2]), acc_dp.mean().abs_rel, 5e-5 + 1e-9);
  EXPECT_NE(r.out.find("camera height: mean |h_c - h_gt|"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("layout (2 images"), std::string::npos) << r.out;
}

// Real files (optional, ../shared/data): a PanoContext panorama at 1024×512 with HoHoNet's
// predicted depth (uint16 mm) and layout (HorizonNet corner text at 1024×512) as the "GT". Checks
// the resizing paths: the image to the network's grid (bicubic), the depth map to it (nearest),
// the corners from the image's pixels to the grid. Expected values from the API in this process
// (the same inference) and metrics/; tolerances as above.
// A list whose GT has no depth pixels (layout or height only, e.g. ZInD): no depth table, since
// the compat formula would score the empty mask as perfect (δ1 = 1); the height is still scored.
TEST_F(Cli, EvalWithoutGtDepthPixelsSkipsTheDepthTable) {
  ASSERT_EQ(infer_->rc, 0) << infer_->err;
  TempDir dir;
  const std::vector<float> none(size_t(kW) * kH, std::numeric_limits<float>::quiet_NaN());
  output::write_npy_f32(dir.file("none.npy"), none, kW, kH);
  std::ofstream(dir.file("list.txt")) << inputs_->path["rgb8"] << " none.npy camera_height=1.5\n";
  const CliRun r = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("list.txt")) + " --csv " +
                            shell_quote(dir.file("eval.csv")));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("depth metrics skipped"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("PanoFormer-compat |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera height: mean |h_c - h_gt|"), std::string::npos) << r.out;
  EXPECT_EQ(read_csv(dir.file("eval.csv")).at(0).at("valid_pixels"), "0");
}

// A ZInD pano as the GT (`zind_data.json#pano_7`, a fixture in ZInD's format made here), no GT
// depth ('-'), and layouts given as predictions (layout_prediction=): the GT itself scores 1, an
// offset box the IoU metrics/ computes for it against the converted GT. ZInD's conversion
// (panorama/geometry/dataset_layouts.h): (x_c, z_c) = (−x, y)·scale·metres_per_coordinate.
TEST_F(Cli, EvalScoresLayoutPredictionsAgainstAZindPano) {
  ASSERT_EQ(infer_->rc, 0) << infer_->err;
  TempDir dir;
  const double mpc = 2.5, scale = 0.6, m = mpc * scale, cam = 1.0, ceil = 1.8;
  const std::vector<std::array<double, 2>> local = {{-1.0, -1.2}, {1.4, -1.2}, {1.4, 1.0}, {-1.0, 1.0}};
  nlohmann::json verts = nlohmann::json::array();
  for (const auto& v : local) verts.push_back({v[0], v[1]});
  nlohmann::json pano = {{"image_path", "panos/p7.jpg"},
                         {"floor_plan_transformation", {{"scale", scale}}},
                         {"camera_height", cam},
                         {"ceiling_height", ceil},
                         {"layout_visible", {{"vertices", verts}}},
                         {"layout_raw", {{"vertices", verts}}}};
  nlohmann::json zind = {{"scale_meters_per_coordinate", {{"floor_01", mpc}}},
                         {"merger", {{"floor_01", {{"complete_room_0", {{"partial_room_0", {{"pano_7", pano}}}}}}}}}};
  std::ofstream(dir.file("zind_data.json")) << zind.dump();
  geometry::FloorPlan plan;
  for (const auto& v : local) plan.emplace_back(-v[0] * m, v[1] * m);
  if (geometry::signed_area(plan) < 0) std::reverse(plan.begin(), plan.end());
  const geometry::CornerLayout gt = geometry::corners_from_floor_plan(plan, cam * m, (ceil - cam) * m, kW, kH);
  const geometry::FloorPlan off = {{-1.0, -2.0}, {2.5, -2.0}, {2.5, 1.0}, {-1.0, 1.0}};
  const geometry::CornerLayout pred = geometry::corners_from_floor_plan(off, 1.5, 1.0, kW, kH);
  const auto write_cor = [&](const std::string& name, const geometry::CornerLayout& l) {
    std::ofstream f(dir.file(name));
    f.precision(17);
    for (const auto& p : geometry::to_cor_id(l)) f << p.x() << " " << p.y() << "\n";
  };
  write_cor("gt_as_pred.txt", gt);
  write_cor("off.txt", pred);
  const std::string img = inputs_->path["rgb8"];
  std::ofstream(dir.file("list.txt")) << img << " - zind_data.json#pano_7 layout_prediction=gt_as_pred.txt\n"
                                      << img << " - layout_prediction=off.txt zind_data.json#pano_7/layout_raw "
                                      << "camera_height=" << cam * m << "\n"
                                      << img << " - zind_data.json#pano_7\n";
  const CliRun r = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("list.txt")) + " --csv " +
                            shell_quote(dir.file("eval.csv")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = read_csv(dir.file("eval.csv"));
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "ok");
    EXPECT_EQ(row.at("valid_pixels"), "0");  // '-': no GT depth
    EXPECT_EQ(row.at("layout_corners_gt"), "4");
  }
  // Line 1 scores a given layout and nothing else: no inference, so no camera height either.
  EXPECT_EQ(rows[0].at("camera_height"), "nan");
  EXPECT_NE(rows[1].at("camera_height"), "nan");
  EXPECT_NE(r.out.find("(1 entries only score a given layout, no GT depth or camera height: no inference for them)"),
            std::string::npos) << r.out;
  EXPECT_NEAR(std::stod(rows[0].at("layout_iou2d")), 1.0, 1e-6);
  EXPECT_NEAR(std::stod(rows[0].at("layout_iou3d")), 1.0, 1e-6);
  EXPECT_EQ(rows[0].at("layout_corners"), "4");
  const auto want = metrics::evaluate_layout(pred, gt);
  ASSERT_TRUE(want.gt_valid);
  EXPECT_GT(want.iou3d, 0.2);
  EXPECT_LT(want.iou3d, 0.9);
  EXPECT_NEAR(std::stod(rows[1].at("layout_iou2d")), want.iou2d, 1e-5);
  EXPECT_NEAR(std::stod(rows[1].at("layout_iou3d")), want.iou3d, 1e-5);
  EXPECT_NEAR(std::stod(rows[1].at("camera_height_gt")), cam * m, 1e-6);
  // Line 3 scores the network's own layout: its corner count is the decoded one.
  Model model(engine(), tiny_model());
  const Result res = model.run(img);
  ASSERT_TRUE(res.layout.has_value());
  EXPECT_EQ(std::stoul(rows[2].at("layout_corners")),
            res.layout->decoded.valid ? res.layout->decoded.corners.corners.size() : 0u);

  // Bad lines name the problem.
  std::ofstream(dir.file("bad1.txt")) << img << " - layout_prediction=off.txt\n";
  const CliRun b1 = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("bad1.txt")));
  EXPECT_NE(b1.rc, 0);
  EXPECT_NE(b1.err.find("bad1.txt:1: a layout_prediction needs a GT layout"), std::string::npos) << b1.err;
  std::ofstream(dir.file("bad2.txt")) << img << " - zind_data.json#pano_9\n";
  const CliRun b2 = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("bad2.txt")) + " --csv " +
                             shell_quote(dir.file("bad2.csv")));
  EXPECT_NE(b2.rc, 0);
  EXPECT_NE(b2.err.find("has no pano_9"), std::string::npos) << b2.err;
}

TEST_F(Cli, EvalOnRealFilesMatchesTheApiAndMetrics) {
  const std::string shared = test::shared_dir();
  const std::string d = shared + "/data/panocontext_asmasuxybohhcj";
  if (shared.empty() || !fs::exists(d + "/rgb.png")) GTEST_SKIP() << "no ../shared/data/panocontext_asmasuxybohhcj";
  TempDir dir;
  std::ofstream(dir.file("list.txt")) << d << "/rgb.png " << d << "/depth_pred_hohonet_mm.png 1000 " << d
                                      << "/layout_pred_hohonet_cor.txt camera_height=1.6\n";
  const CliRun r = pagc_cli("eval " + shell_quote(tiny_model()) + " " + shell_quote(dir.file("list.txt")) + " --csv " +
                            shell_quote(dir.file("eval.csv")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = read_csv(dir.file("eval.csv"));
  ASSERT_EQ(rows.size(), 1u);
  const auto& row = rows[0];

  Model model(engine(), tiny_model());
  const Result res = model.run(d + "/rgb.png");
  const cv::Mat png = cv::imread(d + "/depth_pred_hohonet_mm.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  cv::Mat f(png.rows, png.cols, CV_32F), g;
  for (int y = 0; y < png.rows; ++y)
    for (int x = 0; x < png.cols; ++x) {
      const uint16_t v = png.at<uint16_t>(y, x);
      f.at<float>(y, x) = v > 0 ? static_cast<float>(v / 1000.0) : std::numeric_limits<float>::quiet_NaN();
    }
  cv::resize(f, g, cv::Size(kW, kH), 0, 0, cv::INTER_NEAREST);
  std::vector<float> gt(g.begin<float>(), g.end<float>());
  const auto s = metrics::depth_metrics(res.predicted_depth.data(), gt.data(), nullptr, gt.size());
  const auto sf = metrics::depth_metrics(res.fused_depth.data(), gt.data(), nullptr, gt.size());
  EXPECT_GT(s.count, gt.size() * 9 / 10);
  EXPECT_EQ(std::stoul(row.at("valid_pixels")), s.count);
  for (const auto& [name, want] : std::vector<std::pair<std::string, double>>{
           {"dp_mae", s.mae}, {"dp_abs_rel", s.abs_rel}, {"dp_rmse", s.rmse}, {"dp_delta1", s.delta1},
           {"df_mae", sf.mae}, {"df_abs_rel", sf.abs_rel}, {"df_rmse", sf.rmse}, {"df_delta1", sf.delta1},
           {"camera_height", res.camera_height}, {"camera_height_abs_error", std::abs(res.camera_height - 1.6)}})
    EXPECT_NEAR(std::stod(row.at(name)), want, 1e-6 * std::abs(want) + 1e-9) << name;
  // HorizonNet corner text in the 1024×512 image's pixels → the 128×64 grid, angle-preserving.
  const auto cor = geometry::read_cor_txt(d + "/layout_pred_hohonet_cor.txt", 1024, 512);
  geometry::CornerLayout gl;
  gl.width = kW;
  gl.height = kH;
  for (const auto& c : cor.corners)
    gl.corners.push_back({(c.x + 0.5) / 8 - 0.5, (c.y_ceil + 0.5) / 8 - 0.5, (c.y_floor + 0.5) / 8 - 0.5});
  geometry::CornerLayout dt;
  dt.width = kW;
  dt.height = kH;
  ASSERT_TRUE(res.layout.has_value());
  if (res.layout->decoded.valid) dt = to_geometry(res.layout->decoded.corners);
  const auto lm = metrics::evaluate_layout(dt, gl);
  ASSERT_TRUE(lm.gt_valid);
  EXPECT_NEAR(std::stod(row.at("layout_iou2d")), lm.iou2d, 1e-9);
  EXPECT_NEAR(std::stod(row.at("layout_iou3d")), lm.iou3d, 1e-9);
}
