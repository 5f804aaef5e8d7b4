// The layout of a tilted photo, levelled, decoded and mapped back (align/photo_layout.h), with the
// committed default model (models/pagc-synth128.safetensors) in-process: held-out synthetic
// rooms (seeds 990000–990003, never trained on) are rendered by a tilted camera at 1024×512
// (synth/tilted_panorama.h, ray cast per pixel), levelled by the vanishing point estimate, run
// at the model's 256×128, and the decoded ceiling/floor boundaries mapped into the photo. Their
// distance to the true boundaries as the tilted photo shows them (the exact per-column
// boundaries of the room, render_boundaries at 4096 columns, mapped with the TRUE rotation) is
// measured in photo pixels. For contrast the same photo is run without levelling: the network,
// trained on upright rooms, then misses the tilted boundaries by several times as much.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panorama/align/gravity_rotation.h"
#include "panorama/align/pano_rotation.h"
#include "panorama/align/panorama_alignment.h"
#include "panorama/align/photo_layout.h"
#include "api/internal/pagc_internal.h"
#include "panorama/geometry/conventions.h"
#include "panorama/geometry/room_polygon.h"
#include "synth/room_generator.h"
#include "synth/tilted_panorama.h"
#include "test_support.h"

using namespace pagc;
using namespace pagc::align;

namespace {

constexpr int kW = 1024, kH = 512;  // the photo

// Dense true boundary points in the photo: the upright room's exact boundary per column of a
// fine grid, seen through the true tilt.
std::vector<Eigen::Vector2d> true_boundary(const std::vector<double>& phi, const Eigen::Matrix3d& r_true) {
  const int wf = static_cast<int>(phi.size());
  std::vector<Eigen::Vector2d> pts;
  for (int x = 0; x < wf; ++x) {
    if (!std::isfinite(phi[x])) continue;
    double th = 0, ph = 0;
    geometry::direction_to_angles(r_true.transpose() * geometry::ray_direction(geometry::longitude(x, wf), phi[x]),
                                  &th, &ph);
    pts.emplace_back(geometry::column_of(th, kW), geometry::row_of(ph, kH));
  }
  return pts;
}

// Mean distance (photo pixels) from each predicted point to the nearest true point, seam-aware.
double mean_distance(const std::vector<Eigen::Vector2d>& pred, const std::vector<Eigen::Vector2d>& truth) {
  double s = 0;
  int n = 0;
  for (const auto& p : pred) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    double best = 1e30;
    for (const auto& t : truth) {
      double dx = std::abs(p.x() - t.x());
      dx = std::min(dx, kW - dx);
      best = std::min(best, dx * dx + (p.y() - t.y()) * (p.y() - t.y()));
    }
    s += std::sqrt(best);
    ++n;
  }
  return n ? s / n : INFINITY;
}

output::LayoutColumns columns_of(const Result& r) {
  output::LayoutColumns c;
  c.height = r.height;
  c.phi_ceil = r.layout->phi_ceil;
  c.phi_floor = r.layout->phi_floor;
  return c;
}

TEST(AlignLayout, MappedBackBoundariesLieOnTheTiltedPhotosBoundaries) {
  const std::string model_path = test::source_dir() + "/models/pagc-synth128.safetensors";
  ASSERT_TRUE(std::filesystem::is_regular_file(model_path)) << model_path << " is missing";
  Engine engine;
  Model model(engine, model_path);
  const int mw = model.input_width(), mh = model.input_height();
  const struct {
    uint64_t seed;
    double pitch, roll;
  } cases[] = {{990000, 9.0, -6.0}, {990001, -8.0, 7.0}, {990002, 6.0, 10.0}, {990003, -10.0, -5.0}};
  synth::RenderOptions ro;
  ro.width = kW;
  ro.height = kH;
  ro.rgb_samples = 2;  // as the training renders
  double sum_aligned = 0, sum_plain = 0, worst_aligned = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE("seed " + std::to_string(c.seed));
    const synth::SynthScene scene = synth::generate_room(c.seed);
    const Eigen::Matrix3d r_true = rotation_from_pitch_roll(c.pitch, c.roll);
    const RgbImage photo = synth::render_tilted_rgb(scene, r_true, ro);
    const geometry::ColumnBoundaries gt =
        geometry::render_boundaries(scene.plan, scene.camera_height, scene.ceiling_distance(), 4096);
    const auto gt_ceil = true_boundary(gt.phi_ceil, r_true), gt_floor = true_boundary(gt.phi_floor, r_true);

    std::vector<std::string> warnings;
    const Alignment a = estimate_alignment(photo, {}, AlignSource::Lines, &warnings);
    ASSERT_EQ(a.source, "vanishing-point") << a.note;
    const Result up = model.run(resize_rgb(rotate_panorama(photo, a.rotation), mw, mh));
    ASSERT_TRUE(up.layout.has_value());
    const PhotoLayout mapped = map_layout_to_photo(columns_of(up), nullptr, a.rotation, kW, kH);
    const double d_aligned =
        0.5 * (mean_distance(mapped.ceiling_points, gt_ceil) + mean_distance(mapped.floor_points, gt_floor));

    const Result plain = model.run(resize_rgb(photo, mw, mh));
    const PhotoLayout as_is = map_layout_to_photo(columns_of(plain), nullptr, Eigen::Matrix3d::Identity(), kW, kH);
    const double d_plain =
        0.5 * (mean_distance(as_is.ceiling_points, gt_ceil) + mean_distance(as_is.floor_points, gt_floor));
    std::printf("seed %llu pitch %5.1f roll %5.1f (estimated %6.2f %6.2f): boundary error %.2f px aligned, %.2f px "
                "without (photo 1024x512)\n",
                static_cast<unsigned long long>(c.seed), c.pitch, c.roll, a.pitch_deg, a.roll_deg, d_aligned, d_plain);
    sum_aligned += d_aligned;
    sum_plain += d_plain;
    worst_aligned = std::max(worst_aligned, d_aligned);
  }
  const double n = static_cast<double>(std::size(cases));
  std::printf("mean boundary error: %.2f px aligned (worst %.2f), %.2f px without alignment\n", sum_aligned / n,
              worst_aligned, sum_plain / n);
  // Measured with the fine-tuned default model (lavapipe): 7.22, 2.25, 5.33, 3.78 px aligned (mean
  // 4.64); 19.89, 15.77, 19.45, 17.08 px without (mean 18.05). The aligned error is the model's own boundary error at its
  // 256×128 grid (one model pixel = 4 photo pixels; the estimate adds under 0.1°, 0.3 px), so the
  // bounds are 3 model pixels for any room and a mean under 2; without levelling, at least twice
  // the aligned mean.
  EXPECT_LT(worst_aligned, 12.0);
  EXPECT_LT(sum_aligned / n, 7.5);
  EXPECT_GT(sum_plain, 2.0 * sum_aligned);
}

}  // namespace
