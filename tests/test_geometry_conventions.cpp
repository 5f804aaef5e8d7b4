// docs/spec/GEOMETRY.md §1.1–§1.2 and §2.1: pixel ↔ angle conventions, rays, boundary rows, clamps.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <cmath>

#include "panorama/geometry/conventions.h"

using namespace pagc::geometry;

namespace {
constexpr int W = 1024, H = 512;
}

TEST(GeometryConventions, PixelCentreAngles) {
  // Seam columns sit at θ = ∓(π − π/W); θ = 0 falls between W/2−1 and W/2.
  EXPECT_NEAR(longitude(0, W), -(kPi - kPi / W), 1e-15);
  EXPECT_NEAR(longitude(W - 1, W), kPi - kPi / W, 1e-15);
  EXPECT_NEAR(longitude(W / 2 - 1, W), -kPi / W, 1e-15);
  EXPECT_NEAR(longitude(W / 2, W), kPi / W, 1e-15);
  EXPECT_NEAR(column_of(0.0, W), W / 2 - 0.5, 1e-12);
  // Horizon rows at φ = ∓π/(2H) = ∓0.0030680 rad for H = 512; poles never sampled.
  EXPECT_NEAR(latitude(H / 2 - 1, H), -0.0030680, 5e-8);
  EXPECT_NEAR(latitude(H / 2, H), 0.0030680, 5e-8);
  EXPECT_NEAR(latitude(0, H), -(kPi / 2 - kPi / (2 * H)), 1e-15);
  EXPECT_NEAR(latitude(H - 1, H), kPi / 2 - kPi / (2 * H), 1e-15);
  EXPECT_GT(latitude(H - 1, H), latitude(0, H));  // φ positive below the horizon
}

TEST(GeometryConventions, InverseMapsAndSymmetries) {
  for (double x : {-0.5, 0.0, 17.25, 511.5, 1023.0, 1023.5}) {
    EXPECT_NEAR(column_of(longitude(x, W), W), x, 1e-10);
  }
  for (double y : {-0.5, 0.0, 99.7, 255.5, 511.0}) EXPECT_NEAR(row_of(latitude(y, H), H), y, 1e-10);
  for (int x = 0; x < W; ++x) {
    // flip x → W−1−x maps θ → −θ; roll by k maps θ → θ + 2πk/W
    EXPECT_NEAR(longitude(W - 1 - x, W), -longitude(x, W), 1e-14);
    EXPECT_NEAR(longitude(x + 128, W), longitude(x, W) + 2 * kPi * 128 / W, 1e-13);
  }
}

TEST(GeometryConventions, RayFrame) {
  // θ = 0, φ = 0 looks along +z; θ = π/2 along +x; φ > 0 points down (+y).
  const auto f = ray_direction(0.0, 0.0);
  EXPECT_NEAR(f.z(), 1.0, 1e-15);
  const auto r = ray_direction(kPi / 2, 0.0);
  EXPECT_NEAR(r.x(), 1.0, 1e-15);
  const auto d = ray_direction(0.3, 0.4);
  EXPECT_GT(d.y(), 0.0);
  EXPECT_NEAR(d.norm(), 1.0, 1e-15);
  for (int y = 0; y < H; y += 37)
    for (int x = 0; x < W; x += 53) {
      const Eigen::Vector3d p = 2.5 * pixel_ray(x, y, W, H);
      double th, ph;
      direction_to_angles(p, &th, &ph);
      EXPECT_NEAR(th, longitude(x, W), 1e-12);
      EXPECT_NEAR(ph, latitude(y, H), 1e-12);
    }
}

TEST(GeometryConventions, BoundaryClampMatchesHorizonNetRows) {
  // y_c ∈ [1, H/2−1], y_f ∈ [H/2+1, H−2] (§2.1).
  EXPECT_NEAR(boundary_row(ceiling_latitude_min(H), H), 1.0, 1e-10);
  EXPECT_NEAR(boundary_row(ceiling_latitude_max(H), H), H / 2 - 1.0, 1e-10);
  EXPECT_NEAR(boundary_row(floor_latitude_min(H), H), H / 2 + 1.0, 1e-10);
  EXPECT_NEAR(boundary_row(floor_latitude_max(H), H), H - 2.0, 1e-10);
  EXPECT_DOUBLE_EQ(clamp_ceiling_latitude(0.2, H), ceiling_latitude_max(H));
  EXPECT_DOUBLE_EQ(clamp_floor_latitude(-0.2, H), floor_latitude_min(H));
  EXPECT_DOUBLE_EQ(clamp_floor_latitude(0.4, H), 0.4);
  // Init biases of HorizonNet's head: −0.478 rad ≈ row 178.1, +0.425 rad ≈ row 324.8.
  EXPECT_NEAR(boundary_row(-0.478, H), 512 * (-0.478 / kPi + 0.5) - 0.5, 1e-12);
  int up, lo;
  horizon_rows(H, &up, &lo);
  EXPECT_EQ(up, H / 2 - 1);
  EXPECT_EQ(lo, H / 2);
  horizon_rows(7, &up, &lo);
  EXPECT_EQ(up, 3);
  EXPECT_EQ(lo, 3);
  EXPECT_NEAR(latitude(3, 7), 0.0, 1e-15);  // odd H: the centre row is the horizon
}

TEST(GeometryConventions, TrigTablesAndPeriodicResample) {
  const auto t = make_trig_tables(W, H);
  ASSERT_EQ(t.sin_theta.size(), static_cast<size_t>(W));
  ASSERT_EQ(t.cos_phi.size(), static_cast<size_t>(H));
  EXPECT_NEAR(t.sin_phi[H / 2], std::sin(kPi / (2 * H)), 1e-15);
  EXPECT_NEAR(t.cos_theta[0], std::cos(-(kPi - kPi / W)), 1e-15);
  // |cos φ| ≥ sin(π/(2H)) = 0.00307 at the poles (§3.6)
  EXPECT_NEAR(t.cos_phi[0], std::sin(kPi / (2 * H)), 1e-15);
  // A per-column function sampled at W and resampled to 2W matches the function at 2W
  // (linear periodic interpolation error ~Δθ²/8·|f''|).
  std::vector<double> f(W);
  for (int x = 0; x < W; ++x) f[x] = 2.0 + std::cos(longitude(x, W));
  const auto g = resample_columns_periodic(f, 2 * W);
  const double step = 2 * kPi / W;
  for (int x = 0; x < 2 * W; ++x)
    EXPECT_NEAR(g[x], 2.0 + std::cos(longitude(x, 2 * W)), step * step / 8 + 1e-12);
  // integer-ratio downsampling by 2 is pure interpolation at the midpoints
  const auto h = resample_columns_periodic(f, W / 2);
  EXPECT_NEAR(h[0], 0.5 * (f[0] + f[1]), 1e-15);
}
