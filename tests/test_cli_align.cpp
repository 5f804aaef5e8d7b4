// `pagc align` and `pagc infer --align` as a user runs them (the built binary as a child
// process): a synthetic room photographed by a tilted camera (pitch 7°, roll −4°, ray-cast per
// pixel), the same image as a JPEG carrying an XMP GPano pose, with corrupt XMP, and a
// featureless image; then the committed default model with --align: summary.json's
// "alignment", layout.json's "photo_frame", the upright texture of room.obj; and the bad
// command lines (exit 2) and files (exit 3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "child_process.h"
#include "panorama/align/gravity_rotation.h"
#include "panorama/output/png_file.h"
#include "synth/room_generator.h"
#include "synth/tilted_panorama.h"
#include "read_file.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pagc;

namespace {

constexpr double kPitch = 7.0, kRoll = -4.0;
// The estimate's requirement (test_vertical_vanishing measures 0.02–0.16° at this size).
constexpr double kToleranceDeg = 1.0;

std::string binary() {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return std::string(b ? b : "build") + "/bin/pagc";
}

struct Fixture {
  fs::path dir;
  std::string tilted_png, xmp_jpg, corrupt_jpg, grey_png;
};

std::vector<uint8_t> with_app1_xmp(std::vector<uint8_t> jpg, const std::string& xmp) {
  const std::string hdr = std::string("http://ns.adobe.com/xap/1.0/") + '\0';
  const size_t len = 2 + hdr.size() + xmp.size();
  std::vector<uint8_t> seg = {0xFF, 0xE1, static_cast<uint8_t>(len >> 8), static_cast<uint8_t>(len & 0xFF)};
  seg.insert(seg.end(), hdr.begin(), hdr.end());
  seg.insert(seg.end(), xmp.begin(), xmp.end());
  jpg.insert(jpg.begin() + 2, seg.begin(), seg.end());
  return jpg;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& b) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(std::fwrite(b.data(), 1, b.size(), f), b.size());
  std::fclose(f);
}

const Fixture& fixture() {
  static Fixture fx = [] {
    Fixture f;
    std::string t = (fs::temp_directory_path() / "pagc_cli_align_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    f.dir = t;
    static fs::path cleanup = f.dir;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(cleanup, ec);
    });
    synth::RenderOptions ro;
    ro.width = 1024;
    ro.height = 512;
    ro.rgb_samples = 1;
    const RgbImage img = synth::render_tilted_rgb(synth::generate_room(990130),
                                                  align::rotation_from_pitch_roll(kPitch, kRoll), ro);
    const cv::Mat bgr = output::bgr_mat_from_rgb(img, "test", "tilted");
    f.tilted_png = (f.dir / "tilted.png").string();
    cv::imwrite(f.tilted_png, bgr);
    std::vector<uint8_t> jpg;
    cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, 95});
    const std::string xmp =
        "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\"><rdf:RDF><rdf:Description GPano:PosePitchDegrees=\"-4.5\" "
        "GPano:PoseRollDegrees=\"2.25\"/></rdf:RDF></x:xmpmeta>";
    f.xmp_jpg = (f.dir / "xmp.jpg").string();
    write_bytes(f.xmp_jpg, with_app1_xmp(jpg, xmp));
    f.corrupt_jpg = (f.dir / "corrupt.jpg").string();
    write_bytes(f.corrupt_jpg, with_app1_xmp(jpg, xmp.substr(0, 60)));
    f.grey_png = (f.dir / "grey.png").string();
    cv::imwrite(f.grey_png, cv::Mat(256, 512, CV_8UC3, cv::Scalar(120, 120, 120)));
    return f;
  }();
  return fx;
}

test::RunResult pagc(const std::string& args) { return test::run_command(test::shell_quote(binary()) + " " + args); }

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream ss(s);
  for (std::string l; std::getline(ss, l);)
    if (l.rfind("pagc: validation:", 0) != 0) out.push_back(l);
  return out;
}

void expect_usage_error(const test::RunResult& r, int code, const std::string& needle) {
  EXPECT_EQ(r.exit_code, code) << r.how_it_ended() << "\n" << r.error;
  const auto l = lines_of(r.error);
  ASSERT_EQ(l.size(), 1u) << r.error;
  EXPECT_EQ(l[0].rfind("pagc: ", 0), 0u) << l[0];
  EXPECT_NE(l[0].find(needle), std::string::npos) << "'" << needle << "' not in " << l[0];
}

TEST(CliAlign, EstimatesTheTiltAndLevelsThePanorama) {
  const Fixture& f = fixture();
  const auto r = pagc("align " + test::shell_quote(f.tilted_png) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.error;
  const auto j = nlohmann::json::parse(r.output)["alignment"];
  EXPECT_EQ(j["source"], "vanishing-point");
  EXPECT_NEAR(j["pitch_deg"].get<double>(), kPitch, kToleranceDeg);
  EXPECT_NEAR(j["roll_deg"].get<double>(), kRoll, kToleranceDeg);
  EXPECT_GE(j["segments"].get<int>(), 8);
  const Eigen::Matrix3d expect = align::rotation_from_pitch_roll(j["pitch_deg"], j["roll_deg"]);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["rotation_photo_to_upright"][i][k].get<double>(), expect(i, k), 1e-12);

  const std::string up = (f.dir / "upright.png").string();
  const auto w = pagc("align " + test::shell_quote(f.tilted_png) + " -o " + test::shell_quote(up));
  ASSERT_EQ(w.exit_code, 0) << w.error;
  EXPECT_NE(w.output.find("source vanishing-point"), std::string::npos) << w.output;
  EXPECT_NE(w.output.find("upright panorama"), std::string::npos) << w.output;
  const cv::Mat upm = cv::imread(up);
  EXPECT_EQ(upm.cols, 1024);
  EXPECT_EQ(upm.rows, 512);
  // The levelled panorama is level: what is left is the estimate's error plus one resampling.
  const auto again = pagc("align " + test::shell_quote(up) + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.error;
  const auto a2 = nlohmann::json::parse(again.output)["alignment"];
  EXPECT_LT(std::abs(a2["pitch_deg"].get<double>()), kToleranceDeg);
  EXPECT_LT(std::abs(a2["roll_deg"].get<double>()), kToleranceDeg);
}

TEST(CliAlign, XmpPoseFirstLinesOnRequestCorruptXmpIgnored) {
  const Fixture& f = fixture();
  const auto x = pagc("align " + test::shell_quote(f.xmp_jpg) + " --json");
  ASSERT_EQ(x.exit_code, 0) << x.error;
  const auto jx = nlohmann::json::parse(x.output)["alignment"];
  EXPECT_EQ(jx["source"], "xmp");
  EXPECT_DOUBLE_EQ(jx["pitch_deg"].get<double>(), -4.5);
  EXPECT_DOUBLE_EQ(jx["roll_deg"].get<double>(), 2.25);
  const auto l = pagc("align " + test::shell_quote(f.xmp_jpg) + " --source lines --json");
  ASSERT_EQ(l.exit_code, 0) << l.error;
  const auto jl = nlohmann::json::parse(l.output)["alignment"];
  EXPECT_EQ(jl["source"], "vanishing-point");
  EXPECT_NEAR(jl["pitch_deg"].get<double>(), kPitch, kToleranceDeg);  // JPEG at quality 95
  EXPECT_NEAR(jl["roll_deg"].get<double>(), kRoll, kToleranceDeg);

  const auto c = pagc("align " + test::shell_quote(f.corrupt_jpg));
  ASSERT_EQ(c.exit_code, 0) << c.error;
  const auto warn = lines_of(c.error);
  ASSERT_EQ(warn.size(), 1u) << c.error;
  EXPECT_NE(warn[0].find("pagc: warning: XMP packet is truncated"), std::string::npos) << warn[0];
  EXPECT_NE(c.output.find("source vanishing-point"), std::string::npos) << c.output;
}

TEST(CliAlign, FeaturelessImageIsUsedAsItIs) {
  const Fixture& f = fixture();
  const auto r = pagc("align " + test::shell_quote(f.grey_png) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.error;
  const auto j = nlohmann::json::parse(r.output)["alignment"];
  EXPECT_EQ(j["source"], "none");
  EXPECT_EQ(j["pitch_deg"].get<double>(), 0.0);
  EXPECT_EQ(j["rotation_photo_to_upright"][1][1].get<double>(), 1.0);
  const auto warn = lines_of(r.error);
  ASSERT_EQ(warn.size(), 1u) << r.error;
  EXPECT_NE(warn[0].find("no vertical vanishing point"), std::string::npos) << warn[0];
}

TEST(CliAlign, BadCommandLinesAndFiles) {
  const Fixture& f = fixture();
  const std::string img = test::shell_quote(f.tilted_png);
  expect_usage_error(pagc("align " + img + " -o " + test::shell_quote((f.dir / "up.jpg").string())), 2, "*.png");
  expect_usage_error(pagc("align " + img + " --source gravity"), 2, "--source");
  expect_usage_error(pagc("align " + test::shell_quote((f.dir / "missing.png").string())), 3, "missing.png");
  const std::string model = test::shell_quote(test::source_dir() + "/models/pagc-synth128.safetensors");
  expect_usage_error(pagc("infer " + model + " " + img + " --align --force-resize -o " +
                          test::shell_quote((f.dir / "never").string())),
                     2, "--force-resize");
  expect_usage_error(pagc("infer " + model + " " + img + " --align=sideways"), 2, "--align");
  EXPECT_FALSE(fs::exists(f.dir / "never" / "tilted.summary.json"));
  const auto help = pagc("--help");
  EXPECT_NE(help.output.find("align"), std::string::npos);
  const auto ih = pagc("infer --help");
  EXPECT_NE(ih.output.find("--align"), std::string::npos);
  EXPECT_NE(ih.output.find(".upright.png"), std::string::npos);
}

TEST(CliAlign, InferAlignWritesTheAlignmentAndMapsTheLayout) {
  const Fixture& f = fixture();
  const std::string model = test::source_dir() + "/models/pagc-synth128.safetensors";
  ASSERT_TRUE(fs::is_regular_file(model));
  const fs::path out = f.dir / "infer";
  const auto r = pagc("infer " + test::shell_quote(model) + " " + test::shell_quote(f.tilted_png) + " --align -o " +
                      test::shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.error;
  const auto s = nlohmann::json::parse(test::read_file(out / "tilted.summary.json"));
  const auto& a = s["alignment"];
  EXPECT_EQ(a["source"], "vanishing-point");
  EXPECT_NEAR(a["pitch_deg"].get<double>(), kPitch, kToleranceDeg);
  EXPECT_NEAR(a["roll_deg"].get<double>(), kRoll, kToleranceDeg);
  ASSERT_EQ(a["rotation_photo_to_upright"].size(), 3u);
  EXPECT_NE(a["frames"].get<std::string>().find("upright (gravity) frame"), std::string::npos);
  EXPECT_TRUE(s["outputs"].contains("upright_png"));
  const auto l = nlohmann::json::parse(test::read_file(out / "tilted.layout.json"));
  ASSERT_TRUE(l.contains("photo_frame"));
  const auto& pf = l["photo_frame"];
  EXPECT_EQ(pf["width"], l["width"]);
  EXPECT_EQ(pf["height"], l["height"]);
  EXPECT_EQ(pf["floor_boundary_px"].size(), l["columns"]["floor_row"].size());
  // The photo-frame rows differ from the upright ones by the tilt: 7° of pitch moves the floor
  // boundary by tens of rows somewhere along it (at 1024x512, 7° is 20 rows).
  double max_shift = 0;
  const double scale = pf["height"].get<double>() / 512.0;
  for (size_t x = 0; x < pf["floor_boundary_px"].size(); ++x)
    if (!pf["floor_boundary_px"][x].is_null() && !l["columns"]["floor_row"][x].is_null())
      max_shift = std::max(max_shift, std::abs(pf["floor_boundary_px"][x][1].get<double>() -
                                               l["columns"]["floor_row"][x].get<double>()));
  EXPECT_GT(max_shift, 10.0 * scale);
  const std::string mtl = test::read_file(out / "tilted.room.mtl");
  if (!mtl.empty()) EXPECT_NE(mtl.find("tilted.upright.png"), std::string::npos) << mtl;
  EXPECT_TRUE(fs::is_regular_file(out / "tilted.upright.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "tilted.layout.png"));

  // --align=xmp on a file without a pose: used as it is, a warning, the identity.
  const fs::path out2 = f.dir / "infer_xmp";
  const auto r2 = pagc("infer " + test::shell_quote(model) + " " + test::shell_quote(f.tilted_png) +
                       " --align=xmp -o " + test::shell_quote(out2.string()));
  ASSERT_EQ(r2.exit_code, 0) << r2.error;
  const auto s2 = nlohmann::json::parse(test::read_file(out2 / "tilted.summary.json"));
  EXPECT_EQ(s2["alignment"]["source"], "none");
  EXPECT_EQ(s2["alignment"]["rotation_photo_to_upright"][0][0].get<double>(), 1.0);
  bool warned = false;
  for (const auto& w : s2["warnings"]) warned = warned || w.get<std::string>().find("no XMP GPano") != std::string::npos;
  EXPECT_TRUE(warned) << s2["warnings"].dump();
}

}  // namespace
