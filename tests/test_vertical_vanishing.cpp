// The vertical vanishing point (align/vertical_vanishing.h) and the source choice
// (align/panorama_alignment.h): synthetic rooms rendered by a camera with a known pitch/roll
// (synth/tilted_panorama.h, ray-cast per pixel, no resampling), a real upright panorama rotated by
// known angles, a featureless image (no estimate: source "none", identity, a warning), and the
// XMP-first order of "auto".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panorama/align/gravity_rotation.h"
#include "panorama/align/pano_rotation.h"
#include "panorama/align/panorama_alignment.h"
#include "panorama/align/vertical_vanishing.h"
#include "synth/room_generator.h"
#include "synth/tilted_panorama.h"
#include "test_support.h"

using namespace pagc;
using namespace pagc::align;

namespace {

struct Tilt {
  uint64_t seed;
  double pitch, roll;
};

// The requirement of the issue: every estimate within 1° of the true pitch and roll.
constexpr double kToleranceDeg = 1.0;

TEST(VerticalVanishing, SyntheticRoomsWithKnownTilt) {
  const Tilt tilts[] = {{990100, 0.0, 0.0},  {990101, 6.0, 0.0},    {990102, 0.0, -8.0},
                        {990103, 10.0, 4.0}, {990104, -12.0, 7.5}, {990105, 3.0, -15.0},
                        {990106, -20.0, -5.0}, {990107, 15.0, 18.0}};
  synth::RenderOptions ro;
  ro.width = 1024;
  ro.height = 512;
  ro.rgb_samples = 1;
  double worst = 0, sum = 0;
  int n = 0;
  for (const Tilt& t : tilts) {
    SCOPED_TRACE("seed " + std::to_string(t.seed) + " pitch " + std::to_string(t.pitch) + " roll " +
                 std::to_string(t.roll));
    const synth::SynthScene scene = synth::generate_room(t.seed);
    const RgbImage img = synth::render_tilted_rgb(scene, rotation_from_pitch_roll(t.pitch, t.roll), ro);
    const VerticalEstimate v = estimate_vertical(img);
    ASSERT_TRUE(v.found) << v.note;
    double pitch = 0, roll = 0;
    pitch_roll_from_down(v.down, &pitch, &roll);
    const Eigen::Vector3d truth = rotation_from_pitch_roll(t.pitch, t.roll).transpose() * Eigen::Vector3d::UnitY();
    const double err = angle_between_deg(v.down, truth);
    std::printf("seed %llu true pitch %6.2f roll %6.2f -> %7.3f %7.3f  error %.3f deg, %d of %d segments, "
                "residual %.3f deg\n",
                static_cast<unsigned long long>(t.seed), t.pitch, t.roll, pitch, roll, err, v.segments, v.candidates,
                v.residual_deg);
    EXPECT_NEAR(pitch, t.pitch, kToleranceDeg);
    EXPECT_NEAR(roll, t.roll, kToleranceDeg);
    EXPECT_GE(v.segments, 8);
    worst = std::max(worst, err);
    sum += err;
    ++n;
  }
  std::printf("synthetic rooms: mean error %.3f deg, worst %.3f deg over %d tilts\n", sum / n, worst, n);
}

TEST(VerticalVanishing, RealUprightPanoramaRotatedByKnownAngles) {
  const std::string dir = test::shared_dir();
  const std::string path = dir + "/data/panocontext_horizonnet_demo/demo_aligned_rgb.png";
  if (dir.empty() || !std::filesystem::is_regular_file(path))
    GTEST_SKIP() << "real panorama " << path << " is absent (../shared/data is not part of the repository)";
  const RgbImage upright = load_panorama(path);
  // HorizonNet levelled this one with its own vanishing points; ours must agree to within the
  // tolerance (its residual tilt becomes part of every rotated case's truth below).
  const VerticalEstimate v0 = estimate_vertical(upright);
  ASSERT_TRUE(v0.found) << v0.note;
  const double tilt0 = angle_between_deg(v0.down, Eigen::Vector3d::UnitY());
  std::printf("demo_aligned_rgb.png as given: tilt %.3f deg (%d segments)\n", tilt0, v0.segments);
  EXPECT_LT(tilt0, kToleranceDeg);
  const double cases[][2] = {{5.0, 0.0}, {0.0, 6.0}, {-9.0, 4.0}, {12.0, -10.0}};
  for (const auto& c : cases) {
    SCOPED_TRACE("pitch " + std::to_string(c[0]) + " roll " + std::to_string(c[1]));
    const Eigen::Matrix3d r = rotation_from_pitch_roll(c[0], c[1]);
    // The tilted photo: its ray d looks along R·d in the upright image, so it is the upright image
    // rotated by Rᵀ (upright → photo).
    const RgbImage tilted = rotate_panorama(upright, r.transpose());
    const VerticalEstimate v = estimate_vertical(tilted);
    ASSERT_TRUE(v.found) << v.note;
    double pitch = 0, roll = 0;
    pitch_roll_from_down(v.down, &pitch, &roll);
    const Eigen::Vector3d truth = r.transpose() * v0.down;  // the scene's gravity as the photo sees it
    const double err = angle_between_deg(v.down, truth);
    std::printf("demo rotated pitch %6.2f roll %6.2f -> %7.3f %7.3f  error %.3f deg (%d segments)\n", c[0], c[1],
                pitch, roll, err, v.segments);
    EXPECT_LT(err, kToleranceDeg);
    EXPECT_NEAR(pitch, c[0], kToleranceDeg + tilt0);
    EXPECT_NEAR(roll, c[1], kToleranceDeg + tilt0);
  }
}

// HorizonNet's demo panorama as photographed (tilted), against the vanishing points HorizonNet's
// own preprocessing found for it (demo_VP.txt, three orthogonal directions, z up in its frame).
// The frames differ in yaw and axis names, so the comparison is the tilt: the angle between the
// vertical and the image's own vertical axis.
TEST(VerticalVanishing, RealTiltedPanoramaAgreesWithHorizonNet) {
  const std::string dir = test::shared_dir() + "/data/panocontext_horizonnet_demo";
  if (test::shared_dir().empty() || !std::filesystem::is_regular_file(dir + "/demo.png"))
    GTEST_SKIP() << dir << "/demo.png is absent (../shared/data is not part of the repository)";
  std::FILE* f = std::fopen((dir + "/demo_VP.txt").c_str(), "r");
  ASSERT_NE(f, nullptr);
  double best = 90;
  for (int k = 0; k < 3; ++k) {
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::fscanf(f, "%lf %lf %lf", &x, &y, &z), 3);
    best = std::min(best, std::acos(std::min(1.0, std::abs(z) / std::sqrt(x * x + y * y + z * z))) * 180.0 /
                              3.14159265358979323846);
  }
  std::fclose(f);
  const VerticalEstimate v = estimate_vertical(load_panorama(dir + "/demo.png"));
  ASSERT_TRUE(v.found) << v.note;
  const double tilt = angle_between_deg(v.down, Eigen::Vector3d::UnitY());
  double pitch = 0, roll = 0;
  pitch_roll_from_down(v.down, &pitch, &roll);
  std::printf("demo.png: tilt %.3f deg (pitch %.3f, roll %.3f; %d segments); HorizonNet's vertical VP: %.3f deg\n",
              tilt, pitch, roll, v.segments, best);
  EXPECT_NEAR(tilt, best, kToleranceDeg);
}

TEST(VerticalVanishing, FeaturelessImageGivesNoEstimateAndAWarning) {
  RgbImage grey;
  grey.width = 512;
  grey.height = 256;
  grey.rgb.assign(3 * 512 * 256, 128);
  const VerticalEstimate v = estimate_vertical(grey);
  EXPECT_FALSE(v.found);
  EXPECT_EQ(v.detected, 0);
  EXPECT_NE(v.note.find("near-vertical"), std::string::npos) << v.note;
  std::vector<std::string> warnings;
  const Alignment a = estimate_alignment(grey, {}, AlignSource::Auto, &warnings);
  EXPECT_EQ(a.source, "none");
  EXPECT_TRUE(a.rotation.isIdentity(0.0));
  EXPECT_EQ(a.pitch_deg, 0.0);
  EXPECT_EQ(a.roll_deg, 0.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no vertical vanishing point"), std::string::npos) << warnings[0];
}

// A --vfov canvas: the photo's band in the middle, its edge rows replicated into the padding.
// Edge rows with strong columns make exactly vertical streaks in the padding that are no edges;
// with the band's rows given they are not used (no candidate is left).
TEST(VerticalVanishing, PaddingRowsOfAPartialPanoramaAreIgnored) {
  RgbImage canvas;
  canvas.width = 1024;
  canvas.height = 512;
  canvas.rgb.assign(3 * 1024 * 512, 128);
  const int top = 171, bottom = 341;  // a 60° band: the padding lies inside the perspective views
  for (int y = 0; y < 512; ++y) {
    if (y >= top + 3 && y < bottom - 3) continue;  // the band's inside is featureless
    for (int x = 0; x < 1024; ++x)
      for (int c = 0; c < 3; ++c) canvas.rgb[3 * (static_cast<size_t>(y) * 1024 + x) + c] = (x / 32) % 2 ? 230 : 20;
  }
  const VerticalEstimate all = estimate_vertical(canvas);
  EXPECT_GT(all.candidates, 0) << all.note;  // without the rows, the streaks are taken for vertical edges
  VanishingOptions o;
  o.valid_row_begin = top;
  o.valid_row_end = bottom;
  const VerticalEstimate band = estimate_vertical(canvas, o);
  EXPECT_FALSE(band.found);
  EXPECT_EQ(band.candidates, 0) << band.note;
}

// A minimal JPEG header with one XMP APP1 segment (the estimate never decodes the image).
std::vector<uint8_t> jpeg_with_xmp(const std::string& xmp) {
  std::vector<uint8_t> b = {0xFF, 0xD8};
  const std::string hdr = std::string("http://ns.adobe.com/xap/1.0/") + '\0';
  const size_t len = 2 + hdr.size() + xmp.size();
  b.insert(b.end(), {0xFF, 0xE1, static_cast<uint8_t>(len >> 8), static_cast<uint8_t>(len & 0xFF)});
  b.insert(b.end(), hdr.begin(), hdr.end());
  b.insert(b.end(), xmp.begin(), xmp.end());
  b.insert(b.end(), {0xFF, 0xD9});
  return b;
}

TEST(PanoramaAlignment, AutoPrefersXmpAndLinesIgnoresIt) {
  const std::string xmp =
      "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\"><rdf:RDF><rdf:Description GPano:PosePitchDegrees=\"4.5\" "
      "GPano:PoseRollDegrees=\"-2\"/></rdf:RDF></x:xmpmeta>";
  const synth::SynthScene scene = synth::generate_room(990110);
  synth::RenderOptions ro;
  ro.width = 512;
  ro.height = 256;
  ro.rgb_samples = 1;
  const RgbImage img = synth::render_tilted_rgb(scene, rotation_from_pitch_roll(-7.0, 3.0), ro);
  std::vector<std::string> w;
  const Alignment ax = estimate_alignment(img, jpeg_with_xmp(xmp), AlignSource::Auto, &w);
  EXPECT_EQ(ax.source, "xmp");
  EXPECT_DOUBLE_EQ(ax.pitch_deg, 4.5);
  EXPECT_DOUBLE_EQ(ax.roll_deg, -2.0);
  EXPECT_TRUE(ax.rotation.isApprox(rotation_from_pitch_roll(4.5, -2.0), 1e-15));
  EXPECT_TRUE(w.empty());
  const Alignment al = estimate_alignment(img, jpeg_with_xmp(xmp), AlignSource::Lines, &w);
  EXPECT_EQ(al.source, "vanishing-point");
  // 512×256 has half the angular resolution of the 1° cases above: 2° is the bound here.
  EXPECT_NEAR(al.pitch_deg, -7.0, 2.0);
  EXPECT_NEAR(al.roll_deg, 3.0, 2.0);
  EXPECT_GT(al.segments, 0);
  const Alignment an = estimate_alignment(img, {}, AlignSource::Xmp, &w);
  EXPECT_EQ(an.source, "none");
  EXPECT_TRUE(an.rotation.isIdentity(0.0));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("no XMP GPano"), std::string::npos) << w[0];
  EXPECT_THROW(parse_align_source("gravity"), Error);
}

}  // namespace
