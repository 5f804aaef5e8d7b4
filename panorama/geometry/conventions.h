#pragma once
// Equirectangular conventions of docs/spec/GEOMETRY.md §1 (the only place they are written down in code).
//
//   θ(x) = 2π(x + 0.5)/W − π      longitude, increases to the right, θ = 0 looks along +z_c
//   φ(y) = π(y + 0.5)/H − π/2     latitude, POSITIVE BELOW the horizon
//   inverse maps use continuous index coordinates (pixel i's centre is i):
//   x(θ) = W(θ + π)/(2π) − 0.5,   y(φ) = H(φ + π/2)/π − 0.5
//   camera frame: x_c right, y_c DOWN, z_c forward;  d = (cosφ sinθ, sinφ, cosφ cosθ)
//   floor plan (x_c, z_c): θ = atan2(x_c, z_c), ρ = |(x_c, z_c)|
//
// Boundary latitudes are HorizonNet's per-column φ_c < 0 (ceiling) and φ_f > 0 (floor), in
// radians; the matching boundary rows use the same continuous index coordinates (px convention).
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace pagc::geometry {

constexpr double kPi = 3.14159265358979323846;

double longitude(double x, int width);   // θ of continuous column x
double latitude(double y, int height);   // φ of continuous row y
double column_of(double theta, int width);
double row_of(double phi, int height);

// Unit ray of (θ, φ) in the camera frame, and its inverse.
Eigen::Vector3d ray_direction(double theta, double phi);
Eigen::Vector3d pixel_ray(double x, double y, int width, int height);
void direction_to_angles(const Eigen::Vector3d& p, double* theta, double* phi);

// Floor-plan direction u(θ) = (sin θ, cos θ) in (x_c, z_c).
Eigen::Vector2d floor_direction(double theta);

// Boundary row ↔ latitude (HorizonNet: y = H(φ/π + 0.5) − 0.5).
inline double boundary_row(double phi, int height) { return row_of(phi, height); }
inline double boundary_latitude(double row, int height) { return latitude(row, height); }

// HorizonNet's inference clip (§2.1): y_c ∈ [1, H/2−1], y_f ∈ [H/2+1, H−2], in radians.
double ceiling_latitude_min(int height);  // −π/2 + 1.5π/H
double ceiling_latitude_max(int height);  // −π/(2H)
double floor_latitude_min(int height);    // 1.5π/H
double floor_latitude_max(int height);    // π/2 − 1.5π/H
double clamp_ceiling_latitude(double phi_c, int height);
double clamp_floor_latitude(double phi_f, int height);

// Rows that straddle the horizon: {H/2−1, H/2} for even H, the centre row twice for odd H.
void horizon_rows(int height, int* upper, int* lower);

// Logistic function; exact enough in double for any logit.
inline double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// Wrap a column index into [0, W).
inline int wrap_column(int x, int width) {
  const int m = x % width;
  return m < 0 ? m + width : m;
}

// sin/cos of every column's θ and every row's φ, in double: the GPU uploads these as floats
// because the Vulkan built-in trig is only guaranteed to 2^-11 absolute (§3.6).
struct TrigTables {
  int width = 0, height = 0;
  std::vector<double> sin_theta, cos_theta;  // W
  std::vector<double> sin_phi, cos_phi;      // H
};
TrigTables make_trig_tables(int width, int height);

// Periodic linear resampling of a per-column quantity from width w_src to w_dst, mapping each
// destination column's θ to the continuous source column (§3.3, different resolutions).
std::vector<double> resample_columns_periodic(const std::vector<double>& values, int w_dst);

}  // namespace pagc::geometry
