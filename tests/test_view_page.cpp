// `pagc view` end to end: `pagc infer` on the tiny golden model (64×128, all four decoders) into a
// temporary directory, `pagc view` on it, then the page is checked twice:
//  - as a file: self-contained (no http(s) reference), its scene JSON holds the point count,
//    stride and room that depth.npy, layout.json and summary.json give;
//  - in Debian's headless Chromium (SwiftShader WebGL, no network): the page's own #status (it
//    counts every error, unhandled rejection, console.error and console.warn) says it rendered
//    with no problem, the point count, the mean range |P| decoded in the browser equals the one of
//    depth.npy, the room has the decoded corners' walls and WebGL drew pixels; Chromium's log has
//    no console message but the driver's performance notes; a 1280×900 screenshot is saved
//    ($PAGC_BINARY_DIR/test_view_page/) and the 3D canvas in it is not one colour.
// A backbone-only model (the tiny model's decoder tensors dropped) gives a page without a room
// that says so. Bad command lines and inputs give the documented exit codes with one line.
// The installed pagc finds the installed viewer files. Without chromium the browser parts are
// skipped, saying why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "panorama/output/npy_writer.h"
#include "network/weights/safetensors.h"
#include "network/weights/safetensors_writer.h"
#include "child_process.h"
#include "pagc_cli.h"
#include "read_file.h"
#include "temp_dir.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pagc;
using test::CliRun;
using test::read_file;
using test::run_cli;
using test::run_pagc;
using test::shell_quote;

namespace {

constexpr int kWindowW = 1280, kWindowH = 900;

std::string binary_dir() {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return b ? b : "build";
}
std::string tiny_model() { return test::source_dir() + "/tests/data/golden_tiny/weights.safetensors"; }
std::string tiny_image() { return test::source_dir() + "/tests/data/golden_tiny/image.png"; }

void expect_failure(const CliRun& r, int code, const std::string& needle, const std::string& what) {
  EXPECT_EQ(r.rc, code) << what << "\nstderr:\n" << r.err;
  ASSERT_EQ(r.err_lines.size(), 1u) << what << ": expected one error line\n" << r.err;
  EXPECT_EQ(r.err_lines[0].rfind("pagc: ", 0), 0u) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find(needle), std::string::npos) << what << ": '" << needle << "' not in: " << r.err_lines[0];
}

// The scene JSON the page carries (<script type="application/json" id="pagc-data">).
nlohmann::json page_scene(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"pagc-data\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const auto b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

// Where chromium is, or "" (then the browser checks are skipped).
std::string find_chromium() {
  if (const char* c = std::getenv("PAGC_CHROMIUM"); c && *c) return c;
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(c, X_OK) == 0) return c;
  return "";
}

struct BrowserRun {
  int rc = -1;
  std::map<std::string, std::string> status;  // #status's data-* attributes, and "text"
  std::string dom;
  std::vector<std::string> console;  // Chromium's CONSOLE log lines other than driver notes
};

// Headless Chromium, software WebGL (SwiftShader), every host unresolvable (a page that reached
// for the network would log errors), a throw-away profile. `mode`: "--dump-dom" or
// "--screenshot=PATH".
BrowserRun open_in_chromium(const std::string& chromium, const fs::path& page, const std::string& mode,
                            const fs::path& work) {
  static int counter = 0;
  const fs::path profile = work / ("chromium-profile-" + std::to_string(++counter));
  const std::string cmd = "timeout 300 " + shell_quote(chromium) +
                          " --headless=new --no-sandbox --disable-gpu --use-angle=swiftshader"
                          " --enable-unsafe-swiftshader --enable-logging=stderr --v=0 --no-first-run"
                          " --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir=" +
                          shell_quote(profile.string()) + " --window-size=" + std::to_string(kWindowW) + "," +
                          std::to_string(kWindowH) + " --virtual-time-budget=30000 " + mode + " " +
                          shell_quote("file://" + fs::absolute(page).string());
  const CliRun r = run_cli(cmd);
  BrowserRun b;
  b.rc = r.rc;
  b.dom = r.out;
  std::istringstream ss(r.err);
  for (std::string line; std::getline(ss, line);)
    // ANGLE/SwiftShader performance notes ("GPU stall due to ReadPixels") come from the driver.
    if (line.find(":CONSOLE") != std::string::npos &&
        line.find("GL Driver Message (OpenGL, Performance") == std::string::npos)
      b.console.push_back(line);
  std::smatch m;
  if (std::regex_search(b.dom, m, std::regex("<div id=\"status\"([^>]*)>([^<]*)"))) {
    const std::string attrs = m[1], text = m[2];
    b.status["text"] = text;
    const std::regex attr("data-([a-z-]+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(attrs.begin(), attrs.end(), attr); it != std::sregex_iterator(); ++it)
      b.status[(*it)[1]] = (*it)[2];
  }
  return b;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The tiny model's decoder tensors dropped: a depth-only model.
void write_backbone_only_model(const std::string& path) {
  const auto st = SafeTensors::open(tiny_model());
  SafeTensorsWriter w;
  for (const auto& name : st.names()) {
    bool decoder = false;
    for (const char* p : {"seg_bg.", "seg_ir.", "layout.", "pose."}) decoder = decoder || name.rfind(p, 0) == 0;
    if (!decoder) w.add_copy(st, name);
  }
  w.set_metadata("pagc.config", st.metadata().at("pagc.config"));
  w.write(path);
}

class ViewPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = new test::TempDir("pagc_view_");
    const CliRun r = run_pagc("infer " + shell_quote(tiny_model()) + " " + shell_quote(tiny_image()) + " -o " +
                              shell_quote((work_->path() / "out").string()));
    infer_rc_ = r.rc;
    infer_err_ = r.err;
  }
  static void TearDownTestSuite() {
    delete work_;  // removes the directory
    work_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(infer_rc_, 0) << "pagc infer failed:\n" << infer_err_; }

  static fs::path out() { return work_->path() / "out"; }
  static fs::path work() { return work_->path(); }

  static test::TempDir* work_;
  static int infer_rc_;
  static std::string infer_err_;
};
test::TempDir* ViewPage::work_ = nullptr;
int ViewPage::infer_rc_ = -1;
std::string ViewPage::infer_err_;

TEST_F(ViewPage, RendersInHeadlessChromium) {
  const CliRun v = run_pagc("view " + shell_quote(out().string()));
  ASSERT_EQ(v.rc, 0) << v.err;
  const fs::path page = out() / "image.view.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  EXPECT_NE(v.out.find(page.string() + ": "), std::string::npos) << v.out;
  const std::string html = read_file(page);
  EXPECT_FALSE(std::regex_search(html, std::regex("(src|href)\\s*=\\s*[\"']?(https?:)?//"))) << "the page links outside itself";

  // The scene data against the files it came from.
  const nlohmann::json scene = page_scene(html);
  ASSERT_TRUE(scene.is_object()) << "no scene JSON in the page";
  EXPECT_EQ(scene["format"], "pagc-view/1");
  const auto depth = output::read_npy_f32((out() / "image.depth.npy").string());
  ASSERT_EQ(depth.shape, (std::vector<int64_t>{64, 128}));
  const int stride = scene["points"]["stride"];
  EXPECT_EQ(stride, 1);  // 8192 pixels ≤ the default 250000 points
  int64_t valid = 0;
  double sum_range = 0;
  for (int y = 0; y < 64; y += stride)
    for (int x = 0; x < 128; x += stride) {
      const float d = depth.values[size_t(y) * 128 + x];
      if (std::isfinite(d) && d > 0) ++valid, sum_range += d;
    }
  ASSERT_GT(valid, 1000);
  const double mean_range = sum_range / valid;
  EXPECT_EQ(scene["points"]["count"].get<int64_t>(), valid);
  EXPECT_EQ(scene["points"]["color_source"], "panorama");
  EXPECT_EQ(scene["image"]["found"], true);
  EXPECT_EQ(scene["layout_decoder"], true);
  const nlohmann::json layout = nlohmann::json::parse(read_file(out() / "image.layout.json"));
  const nlohmann::json summary = nlohmann::json::parse(read_file(out() / "image.summary.json"));
  ASSERT_TRUE(layout["decode"]["valid"].get<bool>()) << "the tiny model's layout decodes (test premise)";
  const auto& unit = layout["decode"]["floor_plan_unit"];
  const double h_c = summary["camera_height_m"]["value"], h_u = summary["ceiling_distance_m"]["value"];
  ASSERT_TRUE(scene["room"].is_object()) << scene["room_missing"];
  const auto& plan = scene["room"]["floor_plan_m"];
  ASSERT_EQ(plan.size(), unit.size());
  for (size_t i = 0; i < plan.size(); ++i)
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(plan[i][k].get<double>(), unit[i][k].get<double>() * h_c, 1e-9);
  EXPECT_DOUBLE_EQ(scene["room"]["floor_y_m"].get<double>(), h_c);
  EXPECT_DOUBLE_EQ(scene["room"]["ceiling_y_m"].get<double>(), -h_u);
  for (const auto& p : scene["panels"]) EXPECT_TRUE(p.contains("src")) << p["id"] << ": " << p.value("missing", "");

  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (tools/scripts/install_deps.sh --test installs it)";

  const BrowserRun b = open_in_chromium(chromium, page, "--dump-dom", work());
  ASSERT_EQ(b.rc, 0) << "chromium --dump-dom failed";
  ASSERT_FALSE(b.status.empty()) << "no #status in the DOM";
  EXPECT_EQ(b.status.at("state"), "rendered") << b.status.at("text");
  EXPECT_EQ(b.status.at("errors"), "0") << b.status.at("text");
  EXPECT_EQ(b.status.at("warnings"), "0");
  EXPECT_TRUE(b.console.empty()) << "console messages:\n" << joined(b.console);
  ASSERT_TRUE(b.status.count("points")) << b.status.at("text");
  EXPECT_EQ(std::stoll(b.status.at("points")), valid);
  // The browser decoded the base64 float32 positions back to the ranges of depth.npy.
  EXPECT_NEAR(std::stod(b.status.at("mean-range")), mean_range, 1e-6 * mean_range);
  EXPECT_EQ(std::stoi(b.status.at("room-walls")), int(unit.size()));
  const int drawn = std::stoi(b.status.at("drawn-pixels"));
  EXPECT_GT(drawn, 1000) << "WebGL drew almost nothing";
  std::printf("page %.2f MB; chromium: %s\n", html.size() / 1e6, b.status.at("text").c_str());

  // The screenshot, kept for a look.
  const fs::path keep = fs::path(binary_dir()) / "test_view_page";
  fs::create_directories(keep);
  fs::copy_file(page, keep / "image.view.html", fs::copy_options::overwrite_existing);
  const fs::path shot = keep / "screenshot.png";
  fs::remove(shot);
  const BrowserRun s = open_in_chromium(chromium, page, "--screenshot=" + shot.string(), work());
  ASSERT_EQ(s.rc, 0) << "chromium --screenshot failed";
  EXPECT_TRUE(s.console.empty()) << "console messages:\n" << joined(s.console);
  const cv::Mat png = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty()) << "no screenshot at " << shot;
  EXPECT_EQ(png.cols, kWindowW);
  EXPECT_EQ(png.rows, kWindowH);
  // The 3D canvas (where the page says it is) holds more than its clear colour (13, 15, 18).
  int cx = 0, cy = 0, cw = 0, ch = 0;
  ASSERT_EQ(std::sscanf(b.status.at("canvas").c_str(), "%d,%d,%d,%d", &cx, &cy, &cw, &ch), 4);
  ASSERT_GT(cw, 100);
  ASSERT_GT(ch, 100);
  const cv::Rect canvas = cv::Rect(cx, cy, cw, ch) & cv::Rect(0, 0, png.cols, png.rows);
  std::set<uint32_t> colours;
  int not_clear = 0;
  for (int y = canvas.y; y < canvas.y + canvas.height; ++y)
    for (int x = canvas.x; x < canvas.x + canvas.width; ++x) {
      const cv::Vec3b p = png.at<cv::Vec3b>(y, x);  // BGR
      colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
      not_clear += !(p[2] == 13 && p[1] == 15 && p[0] == 18);
    }
  EXPECT_GT(colours.size(), 50u) << "the 3D view is nearly one colour";
  EXPECT_GT(not_clear, 1000);
  std::printf("screenshot %s: %zu colours in the 3D view, %d pixels not the background\n", shot.c_str(),
              colours.size(), not_clear);
}

TEST_F(ViewPage, ModelWithoutLayoutDecoderHasNoRoomAndSaysSo) {
  const fs::path model = work() / "backbone_only.safetensors";
  write_backbone_only_model(model.string());
  const fs::path dir = work() / "no_layout";
  const CliRun inf = run_pagc("infer " + shell_quote(model.string()) + " " + shell_quote(tiny_image()) + " -o " +
                              shell_quote(dir.string()));
  ASSERT_EQ(inf.rc, 0) << inf.err;
  ASSERT_FALSE(fs::exists(dir / "image.layout.json"));
  const fs::path page = work() / "no_layout.html";
  const CliRun v = run_pagc("view " + shell_quote(dir.string()) + " -o " + shell_quote(page.string()));
  ASSERT_EQ(v.rc, 0) << v.err;
  EXPECT_NE(v.out.find("no room mesh: the model has no layout decoder"), std::string::npos) << v.out;
  const nlohmann::json scene = page_scene(read_file(page));
  ASSERT_TRUE(scene.is_object());
  EXPECT_EQ(scene["layout_decoder"], false);
  EXPECT_TRUE(scene["room"].is_null());
  EXPECT_EQ(scene["room_missing"], "the model has no layout decoder");
  EXPECT_EQ(scene["panels"][2]["missing"], "the model has no layout decoder");
  EXPECT_GT(scene["points"]["count"].get<int64_t>(), 1000);

  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (tools/scripts/install_deps.sh --test installs it)";
  const BrowserRun b = open_in_chromium(chromium, page, "--dump-dom", work());
  ASSERT_EQ(b.rc, 0);
  ASSERT_FALSE(b.status.empty()) << "no #status in the DOM";
  EXPECT_EQ(b.status.at("state"), "rendered") << b.status.at("text");
  EXPECT_EQ(b.status.at("errors"), "0");
  EXPECT_EQ(b.status.at("warnings"), "0");
  EXPECT_TRUE(b.console.empty()) << joined(b.console);
  EXPECT_EQ(b.status.at("room-walls"), "0");
  EXPECT_NE(b.status.at("text").find("no room mesh"), std::string::npos) << b.status.at("text");
  EXPECT_NE(b.dom.find("No room mesh: the model has no layout decoder"), std::string::npos);
  EXPECT_GT(std::stoi(b.status.at("drawn-pixels")), 500);
}

TEST_F(ViewPage, StemChoiceAndErrors) {
  // Two results in one directory: --stem is needed, and picks.
  const fs::path two = work() / "two";
  const CliRun inf = run_pagc("infer " + shell_quote(tiny_model()) + " " + shell_quote(tiny_image()) + " " +
                              shell_quote(tiny_image()) + " -o " + shell_quote(two.string()));
  ASSERT_EQ(inf.rc, 0) << inf.err;
  expect_failure(run_pagc("view " + shell_quote(two.string())), 2,
                 "holds 2 results (image, image-2); pick one with --stem", "two stems");
  const CliRun picked = run_pagc("view " + shell_quote(two.string()) + " --stem image-2");
  EXPECT_EQ(picked.rc, 0) << picked.err;
  EXPECT_TRUE(fs::is_regular_file(two / "image-2.view.html"));
  EXPECT_FALSE(fs::exists(two / "image.view.html"));
  expect_failure(run_pagc("view " + shell_quote(two.string()) + " --stem nope"), 3,
                 "no result 'nope' in '" + two.string() + "' (it holds: image, image-2)", "unknown stem");

  const fs::path empty = work() / "empty";
  fs::create_directories(empty);
  expect_failure(run_pagc("view " + shell_quote(empty.string())), 3, "no result in", "empty directory");
  expect_failure(run_pagc("view " + shell_quote((work() / "absent").string())), 3, "is not a directory", "no directory");
  expect_failure(run_pagc("view"), 2, "OUT_DIR", "no argument");

  // Help and a bad option.
  const CliRun help = run_pagc("--help");
  EXPECT_NE(help.out.find("view"), std::string::npos) << help.out;
  const CliRun view_help = run_pagc("view --help");
  EXPECT_EQ(view_help.rc, 0);
  for (const char* f : {"OUT_DIR", "--stem", "--output", "--max-points", "PAGC_VIEWER_DIR", "Exit codes:"})
    EXPECT_NE(view_help.out.find(f), std::string::npos) << f << " not in\n" << view_help.out;
  expect_failure(run_pagc("view " + shell_quote(out().string()) + " --max-points 0"), 2, "max-points", "zero points");

  // A result without its depth.
  const fs::path partial = work() / "partial";
  fs::create_directories(partial);
  fs::copy_file(out() / "image.summary.json", partial / "image.summary.json");
  expect_failure(run_pagc("view " + shell_quote(partial.string())), 3, "image.depth.npy", "missing depth");

  // No viewer files (a build without npm): the missing file is named.
  expect_failure(run_pagc("view " + shell_quote(out().string()),
                          "PAGC_VIEWER_DIR=" + shell_quote((work() / "nowhere").string())),
                 3, "nowhere/viewer.html.in' is missing", "no viewer directory");
  // An output that cannot be written.
  expect_failure(run_pagc("view " + shell_quote(out().string()) + " -o " +
                          shell_quote((out() / "image.summary.json" / "x.html").string())),
                 5, "image.summary.json", "output under a file");
}

// The panorama moved away: the page still comes out, the points take the depth preview's colours
// and the page says why.
TEST_F(ViewPage, MissingPanoramaColoursByDepthAndSaysSo) {
  const fs::path dir = work() / "moved";
  fs::create_directories(dir);
  for (const char* f : {"image.depth.npy", "image.preview.png", "image.layout.json", "image.layout.png"})
    fs::copy_file(out() / f, dir / f);
  nlohmann::json summary = nlohmann::json::parse(read_file(out() / "image.summary.json"));
  summary["image"]["path"] = (work() / "gone" / "room.png").string();
  std::ofstream(dir / "image.summary.json") << summary.dump();
  const CliRun v = run_pagc("view " + shell_quote(dir.string()));
  ASSERT_EQ(v.rc, 0) << v.err;
  const nlohmann::json scene = page_scene(read_file(dir / "image.view.html"));
  ASSERT_TRUE(scene.is_object());
  EXPECT_EQ(scene["image"]["found"], false);
  EXPECT_EQ(scene["points"]["color_source"], "depth preview");
  EXPECT_NE(scene["panels"][0].value("missing", "").find("gone/room.png' not found"), std::string::npos) << scene["panels"][0];
  bool noted = false;
  for (const auto& n : scene["notes"]) noted = noted || n.get<std::string>().find("coloured by the depth preview") != std::string::npos;
  EXPECT_TRUE(noted) << scene["notes"];
  EXPECT_TRUE(scene["room"].is_object());
}

// cmake --install puts the viewer files beside the binary: the installed pagc, with no
// PAGC_VIEWER_DIR, finds <prefix>/share/pagc/viewer and writes the same page as build/bin/pagc.
TEST_F(ViewPage, InstalledPagcFindsItsViewerFiles) {
  const fs::path prefix = work() / "prefix";
  const CliRun inst = run_cli(shell_quote(PAGC_CMAKE_COMMAND) + " --install " + shell_quote(binary_dir()) +
                              " --prefix " + shell_quote(prefix.string()));
  ASSERT_EQ(inst.rc, 0) << "cmake --install failed:\n" << inst.err;
  for (const char* f : {"viewer.html.in", "viewer.js", "three/three.core.js", "three/three.module.js",
                        "three/OrbitControls.js", "three/LICENSE"})
    EXPECT_TRUE(fs::is_regular_file(prefix / "share/pagc/viewer" / f)) << "not installed: share/pagc/viewer/" << f;
  const fs::path from_build = work() / "from_build.html", from_install = work() / "from_install.html";
  const CliRun a =
      run_pagc("view " + shell_quote(out().string()) + " -o " + shell_quote(from_build.string()), "env -u PAGC_VIEWER_DIR");
  ASSERT_EQ(a.rc, 0) << a.err;
  const CliRun b = run_cli("env -u PAGC_VIEWER_DIR " + shell_quote((prefix / "bin/pagc").string()) + " view " +
                           shell_quote(out().string()) + " -o " + shell_quote(from_install.string()));
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(read_file(from_install), read_file(from_build));
}

}  // namespace
