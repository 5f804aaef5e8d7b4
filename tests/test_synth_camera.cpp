// The synthetic camera (synth/camera_pipeline.h, docs/SYNTH.md "Camera model"): each effect does
// what it claims, measured on images built for it, and the whole pipeline on rendered samples:
//   draws:        same seed → same parameters, ranges, every lens count and patch kind occurs
//   none:         CameraMode::None gives the renderer's rgb unchanged and meta.json has no camera
//   phone:        same seed → same bytes; only rgb.png and meta.json differ from `none`
//   exposure:     the metered luminance times the gain is the drawn target (unclamped cases)
//   tone curve:   0 → 0, ≥ white point → exactly 1 (255), monotone, the table within 1e-4
//   vignetting:   on a flat image, seam / axis = the drawn 1 − v(1 − cos α) ratio to 1e-5
//   seams:        the value steps by the two lenses' exposure ratio across a drawn seam
//   misalignment: the moved lens's sector is the input moved by the recorded pixels
//   tripod:       the patch replaces exactly the rows ≥ H − round(f·H), nothing above its edge
//   noise:        std on a flat patch = √(shot·x + read²) within 2 %; chroma share as drawn
//   blur:         a flat image stays flat; an impulse spreads σ (y) and σ/cos φ (x) within 3 %;
//                 equal to the direct separable sum across the poles to 1e-5
//   JPEG:         q 55 / 95 change the image with PSNR in the stated ranges
// and prints the pipeline's time per image at 256×128 and 1024×512.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>

#include <nlohmann/json.hpp>

#include "panorama/geometry/conventions.h"
#include "synth/camera_model.h"
#include "synth/camera_pipeline.h"
#include "synth/lens_stitching.h"
#include "synth/panorama_blur.h"
#include "synth/sample_files.h"
#include "synth/sensor_noise.h"
#include "synth/synth_rng.h"
#include "synth/synth_sample.h"
#include "synth/tone_curve.h"
#include "synth/tripod_patch.h"
#include "read_file.h"
#include "temp_dir.h"

using namespace pagc;
using namespace pagc::synth;

namespace {

constexpr double kPi = 3.14159265358979323846;

RenderOptions size(int h, int samples = 1) {
  RenderOptions o;
  o.height = h;
  o.width = 2 * h;
  o.rgb_samples = samples;
  return o;
}

CameraOptions camera(CameraMode mode) {
  CameraOptions c;
  c.mode = mode;
  return c;
}

FloatRgbImage flat(int w, int h, float v) {
  FloatRgbImage img(w, h);
  std::fill(img.rgb.begin(), img.rgb.end(), v);
  return img;
}

// A camera with no lens differences: unit exposure and colour, no vignetting, no shift.
CameraModel plain_rig(int lenses, double first_seam_deg) {
  CameraModel m = draw_camera_model(1);
  m.lenses = lenses;
  m.first_seam_deg = first_seam_deg;
  m.lens.assign(lenses, LensParams{});
  m.shifted_lens = -1;
  return m;
}

int column_of_longitude(double theta, int w) {
  double u = std::fmod(theta + kPi, 2 * kPi);
  if (u < 0) u += 2 * kPi;
  return std::min(w - 1, static_cast<int>(u / (2 * kPi) * w));
}

double psnr(const RgbImage& a, const RgbImage& b) {
  double se = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) se += (a.rgb[i] - b.rgb[i]) * double(a.rgb[i] - b.rgb[i]);
  return 10.0 * std::log10(255.0 * 255.0 / (se / a.rgb.size()));
}

}  // namespace

TEST(SynthCamera, DrawsAreDeterministicAndInRange) {
  std::set<int> lens_counts;
  std::set<TripodPatchKind> kinds;
  int misaligned = 0, chroma = 0;
  for (uint64_t seed = 0; seed < 500; ++seed) {
    const CameraModel a = draw_camera_model(seed), b = draw_camera_model(seed);
    ASSERT_EQ(camera_json(a, {}).dump(), camera_json(b, {}).dump()) << seed;
    ASSERT_EQ(static_cast<int>(a.lens.size()), a.lenses);
    lens_counts.insert(a.lenses);
    kinds.insert(a.tripod);
    misaligned += a.shifted_lens >= 0;
    chroma += a.noise_chroma > 0;
    EXPECT_GE(a.jpeg_quality, 55);
    EXPECT_LE(a.jpeg_quality, 95);
    EXPECT_GE(a.tripod_fraction, 0.05);
    EXPECT_LT(a.tripod_fraction, 0.12);
    EXPECT_GE(a.exposure_bias_ev, -1.25);
    EXPECT_LT(a.exposure_bias_ev, 1.25);
    const double y = 0.2126 * a.wb_gain[0] + 0.7152 * a.wb_gain[1] + 0.0722 * a.wb_gain[2];
    EXPECT_NEAR(y, 1.0, 1e-12);  // white balance keeps the luminance
    if (a.wb_cast > 0.5) EXPECT_GT(a.wb_gain[2], a.wb_gain[0]);  // cool: blue over red
    if (a.wb_cast < -0.5) EXPECT_GT(a.wb_gain[0], a.wb_gain[2]);  // warm
  }
  EXPECT_EQ(lens_counts, (std::set<int>{2, 3, 4, 5, 6}));
  EXPECT_EQ(kinds.size(), 4u);
  EXPECT_GT(misaligned, 150);  // p = 0.4 of 500
  EXPECT_LT(misaligned, 250);
  EXPECT_GT(chroma, 250);  // p = 0.6
  EXPECT_NE(camera_json(draw_camera_model(3), {}).dump(), camera_json(draw_camera_model(4), {}).dump());
}

TEST(SynthCamera, NoneIsTheRenderersImage) {
  for (uint64_t seed : {0ULL, 7ULL, 12ULL}) {
    const SynthSample s = make_synth_sample(seed, size(32, 2), {}, camera(CameraMode::None));
    const RenderedPanorama r = render_panorama(generate_room(seed), size(32, 2));
    EXPECT_EQ(s.image.rgb.rgb, r.rgb.rgb) << seed;
    EXPECT_FALSE(synth_meta_json(s).contains("camera"));
  }
}

TEST(SynthCamera, PhoneIsDeterministicAndLeavesTheGroundTruth) {
  test::TempDir tmp("pagc_synth_camera_");
  const std::string d = tmp.path().string();
  const RenderOptions o = size(64, 2);
  write_synth_sample(d + "/none", make_synth_sample(7, o, {}, camera(CameraMode::None)));
  write_synth_sample(d + "/a", make_synth_sample(7, o, {}, camera(CameraMode::Phone)));
  write_synth_sample(d + "/b", make_synth_sample(7, o, {}, camera(CameraMode::Phone)));
  for (const char* f : {"rgb.png", "depth.png", "depth.npy", "background.png", "irregular.png", "labels.png",
                        "layout.txt", "layout.json", "meta.json"}) {
    const std::string a = test::read_file(d + "/a/" + f);
    EXPECT_EQ(a, test::read_file(d + "/b/" + f)) << f;
    const bool camera_file = std::string(f) == "rgb.png" || std::string(f) == "meta.json";
    if (camera_file) EXPECT_NE(a, test::read_file(d + "/none/" + f)) << f;
    else EXPECT_EQ(a, test::read_file(d + "/none/" + f)) << f << " is ground truth: the camera must not touch it";
  }
  // meta.json: the camera block is the only difference.
  nlohmann::ordered_json phone = nlohmann::ordered_json::parse(test::read_file(d + "/a/meta.json"));
  const nlohmann::ordered_json none = nlohmann::ordered_json::parse(test::read_file(d + "/none/meta.json"));
  ASSERT_TRUE(phone.contains("camera"));
  EXPECT_EQ(phone["camera"]["model"], "phone");
  EXPECT_EQ(phone["camera"]["jpeg_quality"], draw_camera_model(7).jpeg_quality);
  phone.erase("camera");
  EXPECT_EQ(phone.dump(), none.dump());
}

TEST(SynthCamera, AutoExposureMetersToTheDrawnTarget) {
  std::vector<double> means;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    const SynthSample s = make_synth_sample(seed, size(32), {}, camera(CameraMode::Phone));
    const CameraModel& m = s.camera;
    const double want = m.exposure_target * std::exp2(m.exposure_bias_ev);
    const double metered = metered_luminance(camera_input_linear(make_synth_sample(seed, size(32), {}, camera(CameraMode::None)).image));
    EXPECT_NEAR(s.camera_applied.metered_luminance, metered, 1e-12 * metered);
    if (s.camera_applied.exposure_gain > 1.0 / 16 && s.camera_applied.exposure_gain < 16)
      EXPECT_NEAR(s.camera_applied.exposure_gain * metered, want, 1e-9 * want) << seed;
    double sum = 0.0;
    for (uint8_t v : s.image.rgb.rgb) sum += v;
    means.push_back(sum / s.image.rgb.rgb.size());
  }
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  std::printf("mean 8-bit level over 24 seeds: %.1f .. %.1f\n", *lo, *hi);
  EXPECT_GT(*hi - *lo, 50.0) << "exposure bias should give dark and bright images";
}

TEST(SynthCamera, ToneCurveClipsAtTheWhitePoint) {
  for (double white : {1.0, 1.6, 2.2, 3.0})
    for (double contrast : {0.0, 0.25, 0.6}) {
      const ToneCurveTable table(white, contrast);
      EXPECT_EQ(tone_curve(0.0, white, contrast), 0.0);
      EXPECT_EQ(tone_curve(white, white, contrast), 1.0);
      EXPECT_EQ(table(static_cast<float>(white)), 1.0f);
      EXPECT_EQ(table(static_cast<float>(4 * white)), 1.0f);
      EXPECT_EQ(table(-0.1f), 0.0f);
      double prev = -1.0, max_err = 0.0;
      for (int i = 0; i <= 20000; ++i) {
        const double x = white * 1.1 * i / 20000;
        const double y = tone_curve(x, white, contrast);
        EXPECT_GE(y, prev);
        prev = y;
        max_err = std::max(max_err, std::abs(y - table(static_cast<float>(x))));
      }
      EXPECT_LT(max_err, 1e-4) << white << " " << contrast;
      // just below the white point is not yet clipped: the shoulder is continuous, no hard step
      EXPECT_GT(tone_curve(0.999 * white, white, contrast), 0.995);
      EXPECT_LT(tone_curve(0.9 * white, white, contrast), 1.0);
    }
  // Through the whole pipeline: a lamp far above the white point after exposure is 255 before the
  // JPEG step (tone 1.0 → 255) and within the JPEG's DC rounding of it after: ≥ 250 in the
  // 16×16 blocks wholly inside it.
  CameraModel m = draw_camera_model(5);
  FloatRgbImage img = flat(256, 128, 0.05f);
  for (int y = 32; y < 80; ++y)
    for (int x = 64; x < 128; ++x)
      for (int c = 0; c < 3; ++c) img.row(y)[3 * x + c] = 1e4f;  // a lamp
  const CameraOutput out = apply_camera(img, m);
  ASSERT_GT(out.applied.exposure_gain * 1e4 * 0.8, m.white_point);
  int low = 255;
  for (int y = 48; y < 64; ++y)
    for (int x = 80; x < 112; ++x)
      for (int c = 0; c < 3; ++c) low = std::min<int>(low, out.rgb.rgb[3 * (static_cast<size_t>(y) * 256 + x) + c]);
  EXPECT_GE(low, 250);
}

TEST(SynthCamera, VignettingDarkensLensEdgesByTheDrawnAmount) {
  for (int lenses : {2, 3, 6}) {
    CameraModel m = plain_rig(lenses, 17.0);
    for (int k = 0; k < lenses; ++k) m.lens[k].vignetting = 0.2 + 0.05 * k;
    m.seam_blend_deg = 0.5;
    const int w = 1024, h = 512;
    FloatRgbImage out = flat(w, h, 0.5f);
    stitch_lenses(out, m, {1, 1, 1}, nullptr);
    const int y = h / 2;  // φ = π/(2H), next to the horizon
    const double phi = geometry::latitude(y, h);
    for (int k = 0; k < lenses; ++k) {
      const double axis = lens_axis_longitude(m, k);
      const int xc = column_of_longitude(axis, w);
      // 2° inside the sector's right seam: beyond the 0.5° blend
      const int xe = column_of_longitude(axis + kPi / lenses - 2.0 * kPi / 180.0, w);
      const double centre = out.row(y)[3 * xc + 1], edge = out.row(y)[3 * xe + 1];
      const double th_c = geometry::longitude(xc, w), th_e = geometry::longitude(xe, w);
      const double v = m.lens[k].vignetting;
      EXPECT_NEAR(centre, 0.5 * (1 - v * (1 - std::cos(phi) * std::cos(th_c - axis))), 1e-6);
      EXPECT_NEAR(edge / centre, lens_vignetting_gain(m, k, th_e, phi) / lens_vignetting_gain(m, k, th_c, phi), 1e-5);
      if (lenses == 2) EXPECT_NEAR(edge / centre, 1 - v * (1 - std::sin(2.0 * kPi / 180)), 0.002);  // α ≈ 88°
      EXPECT_LT(edge, centre);
    }
    // At the poles every lens is at α = 90°: the gain is 1 − v.
    const double pole = out.row(0)[3 * column_of_longitude(lens_axis_longitude(m, 0), w)];
    EXPECT_NEAR(pole / 0.5, 1 - m.lens[0].vignetting * (1 - std::cos(geometry::latitude(0, h))), 1e-5);
  }
}

TEST(SynthCamera, SeamsStepByTheLensExposureRatio) {
  CameraModel m = plain_rig(4, -63.0);
  m.lens[0].exposure = 0.9;
  m.lens[1].exposure = 1.1;
  m.lens[2].exposure = 1.0;
  m.lens[3].exposure = 0.95;
  m.seam_blend_deg = 1.5;
  const int w = 1024, h = 512;
  FloatRgbImage out = flat(w, h, 0.4f);
  stitch_lenses(out, m, {1, 1, 1}, nullptr);
  const double seam = (m.first_seam_deg + 90.0) * kPi / 180.0;  // between lens 0 and lens 1
  const int left = column_of_longitude(seam - 2.0 * kPi / 180, w), right = column_of_longitude(seam + 2.0 * kPi / 180, w);
  const int at = column_of_longitude(seam, w);
  for (int y : {100, 256, 400}) {
    EXPECT_NEAR(out.row(y)[3 * left], 0.4 * 0.9, 1e-6);
    EXPECT_NEAR(out.row(y)[3 * right], 0.4 * 1.1, 1e-6);
    // inside the blend: between the two, half-way at the seam itself (to the column's offset)
    const double mid = out.row(y)[3 * at];
    EXPECT_GT(mid, 0.4 * 0.9);
    EXPECT_LT(mid, 0.4 * 1.1);
    EXPECT_NEAR(mid, 0.4, 0.4 * 0.2 * (0.5 * 360.0 / w / 1.5) + 1e-6);
  }
  EXPECT_EQ(lens_of_longitude(m, seam - 0.01), 0);
  EXPECT_EQ(lens_of_longitude(m, seam + 0.01), 1);
}

TEST(SynthCamera, MisalignedLensIsMovedByTheRecordedPixels) {
  // Up and down (the in-place pass keeps the rows it has overwritten in a ring), 1 and 2 rows.
  const int w = 1024, h = 512;
  FloatRgbImage in(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) in.row(y)[3 * x + c] = static_cast<float>((x * 7 + y * 13 + c) % 97);
  for (double shift_y_deg : {-0.4, 0.4, 0.75}) {
    SCOPED_TRACE(shift_y_deg);
    CameraModel m = plain_rig(3, 40.0);
    m.shifted_lens = 1;
    m.shift_x_deg = 0.9;  // 2.56 px at W = 1024 → 3
    m.shift_y_deg = shift_y_deg;  // ∓1.14 px at H = 512 → ∓1, 2.13 → 2
    CameraApplied a;
    FloatRgbImage out = in;
    stitch_lenses(out, m, {1, 1, 1}, &a);
    const int dy = shift_y_deg > 0.5 ? 2 : shift_y_deg > 0 ? 1 : -1;
    EXPECT_EQ(a.shift_x_px, 3);
    EXPECT_EQ(a.shift_y_px, dy);
    const int xc = column_of_longitude(lens_axis_longitude(m, 1), w);
    const int x0 = column_of_longitude(lens_axis_longitude(m, 0), w);
    for (int y = 0; y < h; y += y < 4 || y > h - 5 ? 1 : 50) {
      const int ys = std::clamp(y - dy, 0, h - 1);
      for (int x = xc - 50; x < xc + 50; ++x)
        ASSERT_EQ(out.row(y)[3 * x], in.row(ys)[3 * (x - 3)]) << x << "," << y;
      for (int x = x0 - 50; x < x0 + 50; ++x) ASSERT_EQ(out.row(y)[3 * x], in.row(y)[3 * x]) << x << "," << y;
    }
  }
}

TEST(SynthCamera, TripodPatchCoversTheDrawnRows) {
  const int w = 512, h = 256;
  FloatRgbImage base(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) base.row(y)[3 * x + c] = static_cast<float>(((x / 4 + y / 4 + c) % 2) * 0.6 + 0.2);
  for (TripodPatchKind kind : {TripodPatchKind::Smear, TripodPatchKind::Disc, TripodPatchKind::Logo}) {
    SCOPED_TRACE(to_string(kind));
    CameraModel m = draw_camera_model(9);
    m.tripod = kind;
    m.tripod_fraction = 0.083;
    FloatRgbImage img = base;
    const int y0 = apply_tripod_patch(img, m);
    EXPECT_EQ(y0, h - 21);  // round(0.083·256) = 21 rows
    EXPECT_EQ(tripod_first_row(m, h), y0);
    const int untouched = kind == TripodPatchKind::Disc ? y0 - std::max(1, static_cast<int>(std::lround(0.01 * h))) : y0;
    for (int y = 0; y < untouched; ++y)
      for (int i = 0; i < 3 * w; ++i) ASSERT_EQ(img.row(y)[i], base.row(y)[i]) << "row " << y;
    long changed = 0, colour = 0, accent = 0;
    double tv = 0.0, tv_base = 0.0;
    for (int y = y0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* p = img.row(y) + 3 * x;
        changed += p[0] != base.row(y)[3 * x] || p[1] != base.row(y)[3 * x + 1];
        colour += p[0] == static_cast<float>(m.tripod_colour[0]) && p[2] == static_cast<float>(m.tripod_colour[2]);
        accent += p[0] == static_cast<float>(m.tripod_accent[0]) && p[2] == static_cast<float>(m.tripod_accent[2]);
        tv += std::abs(p[0] - img.row(y)[3 * ((x + 1) % w)]);
        tv_base += std::abs(base.row(y)[3 * x] - base.row(y)[3 * ((x + 1) % w)]);
      }
    const long patch = static_cast<long>(h - y0) * w;
    EXPECT_GT(changed, patch / 3);
    if (kind == TripodPatchKind::Disc) EXPECT_EQ(colour, patch);
    if (kind == TripodPatchKind::Logo) {
      EXPECT_EQ(colour + accent, patch);
      EXPECT_GT(accent, patch / 10);
      EXPECT_GT(colour, patch / 5);
    }
    if (kind == TripodPatchKind::Smear) EXPECT_LT(tv, 0.05 * tv_base) << "a smear is smooth along the row";
  }
  CameraModel none = draw_camera_model(9);
  none.tripod = TripodPatchKind::None;
  FloatRgbImage img = base;
  EXPECT_EQ(apply_tripod_patch(img, none), -1);
  EXPECT_EQ(img.rgb, base.rgb);
}

TEST(SynthCamera, NoiseStdFollowsTheModel) {
  const int w = 512, h = 256;
  const double shot = 0.004, read = 0.006;
  for (double x : {0.05, 0.3, 0.9})
    for (double chroma : {0.0, 0.5}) {
      FloatRgbImage img = flat(w, h, static_cast<float>(x));
      add_sensor_noise(img, shot, read, chroma, 77);
      const size_t n = static_cast<size_t>(w) * h;
      double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0}, cov_rg = 0.0;
      for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) mean[c] += img.rgb[3 * i + c] / double(n);
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) var[c] += std::pow(img.rgb[3 * i + c] - mean[c], 2) / double(n);
        cov_rg += (img.rgb[3 * i] - mean[0]) * (img.rgb[3 * i + 1] - mean[1]) / double(n);
      }
      const double sigma = std::sqrt(shot * x + read * read);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(std::sqrt(var[c]), sigma, 0.02 * sigma) << x << " " << chroma << " channel " << c;
        EXPECT_NEAR(mean[c], x, 4 * sigma / std::sqrt(double(n)));
      }
      EXPECT_NEAR(cov_rg / std::sqrt(var[0] * var[1]), 1.0 - chroma, 0.02);  // shared share of the variance
    }
  // The normal approximation itself: mean 0, variance 1, symmetric tails.
  double s1 = 0, s2 = 0, s4 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double g = normal_from_bits(mix64(0x1234 + 0x9E3779B97F4A7C15ULL * i));
    s1 += g;
    s2 += g * g;
    s4 += g * g * g * g;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 2.7, 0.05);  // Irwin–Hall(4): kurtosis 3 − 6/(5·4), a Gaussian's is 3
}

TEST(SynthCamera, BlurIsAGaussianOnTheSphere) {
  const int w = 1024, h = 512;
  double sigma_px = 0.0;
  FloatRgbImage f = flat(w, h, 0.7f);
  blur_panorama(f, 0.3, &sigma_px);
  EXPECT_NEAR(sigma_px, 0.3 * h / 180.0, 1e-12);
  for (float v : f.rgb) ASSERT_NEAR(v, 0.7f, 1e-5f);  // rows across the poles included
  FloatRgbImage impulse(w, h);
  impulse.row(h / 2)[3 * 300] = 1.0f;
  FloatRgbImage b = impulse;
  blur_panorama(b, 0.6, &sigma_px);
  double m0 = 0, my = 0, myy = 0, mxx = 0;
  for (int y = h / 2 - 20; y < h / 2 + 20; ++y)
    for (int x = 280; x < 320; ++x) {
      const double v = b.row(y)[3 * x];
      m0 += v;
      myy += v * (y - h / 2) * (y - h / 2);
      mxx += v * (x - 300) * (x - 300);
      my += v * (y - h / 2);
    }
  EXPECT_NEAR(m0, 1.0, 1e-4);
  EXPECT_NEAR(my, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(myy / m0), sigma_px, 0.03 * sigma_px);
  EXPECT_NEAR(std::sqrt(mxx / m0), sigma_px / std::cos(geometry::latitude(h / 2, h)), 0.03 * sigma_px);
  double skipped = -1.0;
  FloatRgbImage c = impulse;
  blur_panorama(c, 0.05, &skipped);
  EXPECT_EQ(c.rgb, impulse.rgb);  // 0.14 px: skipped
  EXPECT_EQ(skipped, 0.0);
}

TEST(SynthCamera, BlurMatchesTheDirectSumAcrossThePoles) {
  // The in-place passes against the separable sum written out: rows beyond a pole are the rows
  // mirrored across it on the opposite column (x + W/2), columns wrap.
  const int w = 64, h = 32;
  FloatRgbImage img(w, h);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<float>(mix64(i) >> 40) * 0x1.0p-24f;
  const double sigma_deg = 9.0;  // 1.6 px: radius 5, so the first rows reach across the pole
  FloatRgbImage out = img;
  double sigma = 0.0;
  blur_panorama(out, sigma_deg, &sigma);
  auto at = [&](int x, int y, int c) {  // the sphere's value of row y (any), column x (any)
    if (y < 0) return img.row(-y - 1)[3 * (((x + w / 2) % w + w) % w) + c];
    if (y >= h) return img.row(2 * h - 1 - y)[3 * (((x + w / 2) % w + w) % w) + c];
    return img.row(y)[3 * ((x % w + w) % w) + c];
  };
  auto gauss = [](double s, int r) {
    std::vector<double> k;
    double sum = 0;
    for (int t = -r; t <= r; ++t) sum += std::exp(-0.5 * t * t / (s * s));
    for (int t = -r; t <= r; ++t) k.push_back(std::exp(-0.5 * t * t / (s * s)) / sum);
    return k;
  };
  const int rv = static_cast<int>(std::ceil(3 * sigma));
  const std::vector<double> kv = gauss(sigma, rv);
  double max_err = 0.0;
  for (int y : {0, 1, 2, 15, 30, 31}) {
    const double sx = sigma / std::max(std::cos(geometry::latitude(y, h)), 0.25);
    const int rh = std::min(static_cast<int>(std::ceil(3 * sx)), w / 2);
    const std::vector<double> kh = gauss(sx, rh);
    for (int x : {0, 5, 40, 63})
      for (int c = 0; c < 3; ++c) {
        double v = 0;
        for (int i = -rh; i <= rh; ++i) {
          double col = 0;
          for (int j = -rv; j <= rv; ++j) col += kv[j + rv] * at(x + i, y + j, c);
          v += kh[i + rh] * col;
        }
        max_err = std::max(max_err, std::abs(v - out.row(y)[3 * x + c]));
      }
  }
  EXPECT_LT(max_err, 1e-5);
}

TEST(SynthCamera, JpegQualityChangesTheImageWithinTheExpectedPsnr) {
  const SynthSample s = make_synth_sample(3, size(256, 1), {}, camera(CameraMode::None));
  const double p55 = psnr(s.image.rgb, jpeg_roundtrip(s.image.rgb, 55));
  const double p95 = psnr(s.image.rgb, jpeg_roundtrip(s.image.rgb, 95));
  std::printf("JPEG PSNR of a rendered 512x256 sample: q55 %.2f dB, q95 %.2f dB\n", p55, p95);
  EXPECT_NE(jpeg_roundtrip(s.image.rgb, 95).rgb, s.image.rgb.rgb);
  EXPECT_GT(p55, 30.0);
  EXPECT_LT(p55, 42.0);
  EXPECT_GT(p95, p55 + 3.0);
  EXPECT_LT(p95, 52.0);
}

TEST(SynthCamera, TimePerImage) {
  // The pipeline alone (input adapter to the decoded JPEG), one thread, median of 7 runs: wall
  // clock and this thread's CPU time (the second is what a loaded machine does not inflate much).
  auto cpu_ms = [] {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  };
  for (int h : {128, 512}) {
    const SynthSample s = make_synth_sample(11, size(h, 1), {}, camera(CameraMode::None));
    for (uint64_t seed : {11ULL, 2ULL}) {
      CameraModel m = draw_camera_model(seed);
      m.blur_sigma_deg = 0.35;  // the widest blur drawn: the slowest case
      std::vector<double> wall, cpu;
      for (int i = 0; i < 7; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_ms();
        const CameraOutput out = apply_camera(camera_input_linear(s.image), m);
        cpu.push_back(cpu_ms() - c0);
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        ASSERT_EQ(out.rgb.width, 2 * h);
      }
      std::sort(wall.begin(), wall.end());
      std::sort(cpu.begin(), cpu.end());
      std::printf("camera pipeline at %dx%d (%d lenses, blur %.2f px): median %.1f ms wall (%.1f..%.1f), %.1f ms CPU\n",
                  2 * h, h, m.lenses, m.blur_sigma_deg * h / 180.0, wall[3], wall[0], wall[6], cpu[3]);
    }
  }
}
