// Rotating equirectangular panoramas and maps (align/pano_rotation.h) and the pitch/roll
// convention (align/gravity_rotation.h):
//   sign convention: pitch raises the photo's centre, roll turns the horizon counter-clockwise;
//                    pitch/roll → R → gravity → pitch/roll is the identity (1e-9 deg)
//   pixel maps:      map_pixel ∘ source_pixel = identity (1e-9 px away from the poles)
//   analytic image:  an image of f(d) = 128 + 100 a·d rotated by R equals the image of
//                    f(Rᵀ d) within 1 level (bilinear on a smooth function + rounding)
//   round trip:      a rendered room rotated by R then Rᵀ: mean error ≤ 3 levels, rows within 10°
//                    of the poles left out (they stretch)
//   tilted render:   rotate_panorama(upright render, Rᵀ) ≈ the ray-cast tilted render
//   depth maps:      depth-aware sampling never invents a depth between two sides of a jump,
//                    nearest returns only source values, identity is exact
// pagc-sanitize: host resampling
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "base/error.h"
#include "panorama/align/gravity_rotation.h"
#include "panorama/align/pano_rotation.h"
#include "panorama/geometry/conventions.h"
#include "synth/panorama_renderer.h"
#include "synth/room_generator.h"
#include "synth/tilted_panorama.h"

using namespace pagc;
using namespace pagc::align;

namespace {

constexpr double kDeg = geometry::kPi / 180.0;

TEST(GravityRotation, SignConventionFollowsGPano) {
  // Pitch +10: the photo's centre direction looks 10° above the horizon (up is −y).
  const Eigen::Vector3d centre = rotation_from_pitch_roll(10.0, 0.0) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(-centre.y()) / kDeg, 10.0, 1e-12);
  // Roll +10: the camera rolled clockwise, so its right axis points below the horizon and a
  // world point on the horizon to the right appears above the photo's centre row (the horizon
  // turned counter-clockwise in the image).
  const Eigen::Matrix3d r = rotation_from_pitch_roll(0.0, 10.0);
  EXPECT_GT((r * Eigen::Vector3d::UnitX()).y(), 0.17);  // sin 10° = 0.1736
  const Eigen::Vector3d right_horizon_in_photo = r.transpose() * Eigen::Vector3d::UnitX();
  EXPECT_LT(right_horizon_in_photo.y(), 0.0);
  for (double p = -80; p <= 80; p += 20)
    for (double q = -170; q <= 170; q += 34) {
      const Eigen::Matrix3d rr = rotation_from_pitch_roll(p, q);
      double p2 = 0, q2 = 0;
      pitch_roll_from_down(rr.transpose() * Eigen::Vector3d::UnitY(), &p2, &q2);
      EXPECT_NEAR(p2, p, 1e-9);
      EXPECT_NEAR(q2, q, 1e-9);
      EXPECT_NEAR((rr * rr.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
    }
}

TEST(PanoRotation, PixelMapsAreInverse) {
  const Eigen::Matrix3d r = rotation_from_pitch_roll(13.0, -7.0);
  const int w = 512, h = 256;
  double worst = 0;
  for (int y = 20; y < h - 20; y += 7)
    for (int x = 0; x < w; x += 11) {
      const Eigen::Vector2d s = source_pixel(r, x, y, w, h);
      const Eigen::Vector2d back = map_pixel(r, s.x(), s.y(), w, h);
      double dx = std::abs(back.x() - x);
      dx = std::min(dx, w - dx);  // the seam
      worst = std::max({worst, dx, std::abs(back.y() - y)});
    }
  EXPECT_LT(worst, 1e-9);
}

RgbImage linear_field_image(const Eigen::Vector3d& a, int w, int h) {
  RgbImage img;
  img.width = w;
  img.height = h;
  img.rgb.resize(3 * static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = 128.0 + 100.0 * a.dot(geometry::pixel_ray(x, y, w, h));
      for (int c = 0; c < 3; ++c) img.rgb[3 * (static_cast<size_t>(y) * w + x) + c] = static_cast<uint8_t>(std::lround(v));
    }
  return img;
}

TEST(PanoRotation, AnalyticImageRotatesExactly) {
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  const Eigen::Matrix3d r = rotation_from_pitch_roll(-9.0, 14.0);
  const int w = 1024, h = 512;
  const RgbImage rotated = rotate_panorama(linear_field_image(a, w, h), r);
  // Destination ray d shows the source at Rᵀd: f(Rᵀd) = 128 + 100 (R a)·d.
  const RgbImage expected = linear_field_image(r * a, w, h);
  int worst = 0;
  for (size_t i = 0; i < rotated.rgb.size(); ++i) worst = std::max(worst, std::abs(rotated.rgb[i] - expected.rgb[i]));
  // Bilinear error of this field is below 0.01 level at this grid; two roundings make 1.
  EXPECT_LE(worst, 1);
}

TEST(PanoRotation, IdentityIsExact) {
  const RgbImage img = linear_field_image(Eigen::Vector3d::UnitX(), 64, 32);
  EXPECT_EQ(rotate_panorama(img, Eigen::Matrix3d::Identity()).rgb, img.rgb);
  std::vector<float> m(64 * 32);
  for (size_t i = 0; i < m.size(); ++i) m[i] = static_cast<float>(i) * 0.25f;
  EXPECT_EQ(rotate_map(m, 64, 32, Eigen::Matrix3d::Identity(), MapSampling::Bilinear), m);
}

double mean_abs_diff(const RgbImage& a, const RgbImage& b, int skip_rows) {
  double s = 0;
  size_t n = 0;
  for (int y = skip_rows; y < a.height - skip_rows; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * (static_cast<size_t>(y) * a.width + x) + c;
        s += std::abs(a.rgb[i] - b.rgb[i]);
        ++n;
      }
  return s / n;
}

TEST(PanoRotation, RoundTripAndTiltedRenderAgree) {
  const synth::SynthScene scene = synth::generate_room(990120);
  synth::RenderOptions ro;
  ro.width = 1024;
  ro.height = 512;
  ro.rgb_samples = 2;
  const RgbImage upright = synth::render_panorama(scene, ro).rgb;
  const Eigen::Matrix3d r = rotation_from_pitch_roll(11.0, -6.0);
  const int skip = ro.height * 10 / 180;  // rows within 10° of a pole
  const RgbImage back = rotate_panorama(rotate_panorama(upright, r), r.transpose());
  const double rt = mean_abs_diff(back, upright, skip);
  // The photo seen by the tilted camera, two ways: resampled, and ray-cast per pixel.
  const RgbImage resampled = rotate_panorama(upright, r.transpose());
  const RgbImage cast = synth::render_tilted_rgb(scene, r, ro);
  const double tilted = mean_abs_diff(resampled, cast, skip);
  std::printf("round trip mean |error| %.3f levels; resampled vs ray-cast tilted render %.3f levels\n", rt, tilted);
  // Two bilinear passes blur the procedural textures a little (measured 0.62); 3 levels of 255 is
  // the bound. One pass against the stratified ray-cast render measured 1.06.
  EXPECT_LT(rt, 3.0);
  EXPECT_LT(tilted, 3.0);
}

TEST(PanoRotation, DepthJumpsAreNotBlended) {
  const int w = 256, h = 128;
  std::vector<float> depth(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) depth[static_cast<size_t>(y) * w + x] = (x / 16) % 2 ? 5.0f : 2.0f;
  const Eigen::Matrix3d r = rotation_from_pitch_roll(7.0, 12.0);
  const auto aware = rotate_map(depth, w, h, r, MapSampling::DepthAware);
  const auto nearest = rotate_map(depth, w, h, r, MapSampling::Nearest);
  const auto bilinear = rotate_map(depth, w, h, r, MapSampling::Bilinear);
  int blended = 0;
  for (size_t i = 0; i < aware.size(); ++i) {
    EXPECT_TRUE(aware[i] == 2.0f || aware[i] == 5.0f) << i << ": " << aware[i];
    EXPECT_TRUE(nearest[i] == 2.0f || nearest[i] == 5.0f) << i;
    blended += bilinear[i] > 2.01f && bilinear[i] < 4.99f;
  }
  EXPECT_GT(blended, 100);  // the contrast: plain bilinear does blend across the jumps
  // A smooth depth (within 5 %) is interpolated, not snapped.
  std::vector<float> smooth(depth.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) smooth[static_cast<size_t>(y) * w + x] = 3.0f + 0.001f * x;
  const auto s2 = rotate_map(smooth, w, h, r, MapSampling::DepthAware);
  std::set<float> src(smooth.begin(), smooth.end());
  int interpolated = 0;
  for (float v : s2) interpolated += !src.count(v);
  EXPECT_GT(interpolated, static_cast<int>(s2.size()) / 2);
  EXPECT_THROW(rotate_map(depth, w + 1, h, r, MapSampling::Nearest), Error);
}

TEST(PanoRotation, PointsRotateLikeRays) {
  const Eigen::Matrix3d r = rotation_from_pitch_roll(20.0, -30.0);
  std::vector<float> xyz = {1.0f, 2.0f, 3.0f, -0.5f, 0.25f, 4.0f};
  const std::vector<float> orig = xyz;
  rotate_points(xyz, r);
  const Eigen::Vector3d p = r * Eigen::Vector3d(1, 2, 3);
  EXPECT_NEAR(xyz[0], p.x(), 1e-6);
  EXPECT_NEAR(xyz[1], p.y(), 1e-6);
  EXPECT_NEAR(xyz[2], p.z(), 1e-6);
  rotate_points(xyz, r.transpose());
  for (size_t i = 0; i < xyz.size(); ++i) EXPECT_NEAR(xyz[i], orig[i], 1e-6);  // float32 storage
}

}  // namespace
