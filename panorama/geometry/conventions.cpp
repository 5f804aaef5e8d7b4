#include "panorama/geometry/conventions.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace pagc::geometry {

double longitude(double x, int width) { return 2.0 * kPi * (x + 0.5) / width - kPi; }
double latitude(double y, int height) { return kPi * (y + 0.5) / height - kPi / 2.0; }
double column_of(double theta, int width) { return width * (theta + kPi) / (2.0 * kPi) - 0.5; }
double row_of(double phi, int height) { return height * (phi + kPi / 2.0) / kPi - 0.5; }

Eigen::Vector3d ray_direction(double theta, double phi) {
  const double c = std::cos(phi);
  return {c * std::sin(theta), std::sin(phi), c * std::cos(theta)};
}

Eigen::Vector3d pixel_ray(double x, double y, int width, int height) {
  return ray_direction(longitude(x, width), latitude(y, height));
}

void direction_to_angles(const Eigen::Vector3d& p, double* theta, double* phi) {
  *theta = std::atan2(p.x(), p.z());
  *phi = std::asin(std::clamp(p.y() / p.norm(), -1.0, 1.0));
}

Eigen::Vector2d floor_direction(double theta) { return {std::sin(theta), std::cos(theta)}; }

double ceiling_latitude_min(int height) { return -kPi / 2.0 + 1.5 * kPi / height; }
double ceiling_latitude_max(int height) { return -kPi / (2.0 * height); }
double floor_latitude_min(int height) { return 1.5 * kPi / height; }
double floor_latitude_max(int height) { return kPi / 2.0 - 1.5 * kPi / height; }

double clamp_ceiling_latitude(double phi_c, int height) {
  return std::clamp(phi_c, ceiling_latitude_min(height), ceiling_latitude_max(height));
}
double clamp_floor_latitude(double phi_f, int height) {
  return std::clamp(phi_f, floor_latitude_min(height), floor_latitude_max(height));
}

void horizon_rows(int height, int* upper, int* lower) {
  *upper = (height - 1) / 2;
  *lower = height / 2;
}

TrigTables make_trig_tables(int width, int height) {
  if (width <= 0 || height <= 0)
    throw Error(ErrorKind::InvalidArgument, "make_trig_tables: width and height must be > 0");
  TrigTables t;
  t.width = width;
  t.height = height;
  t.sin_theta.resize(width);
  t.cos_theta.resize(width);
  t.sin_phi.resize(height);
  t.cos_phi.resize(height);
  for (int x = 0; x < width; ++x) {
    const double th = longitude(x, width);
    t.sin_theta[x] = std::sin(th);
    t.cos_theta[x] = std::cos(th);
  }
  for (int y = 0; y < height; ++y) {
    const double ph = latitude(y, height);
    t.sin_phi[y] = std::sin(ph);
    t.cos_phi[y] = std::cos(ph);
  }
  return t;
}

std::vector<double> resample_columns_periodic(const std::vector<double>& values, int w_dst) {
  const int w_src = static_cast<int>(values.size());
  if (w_src == 0 || w_dst <= 0)
    throw Error(ErrorKind::InvalidArgument, "resample_columns_periodic: empty input or output");
  std::vector<double> out(w_dst);
  for (int x = 0; x < w_dst; ++x) {
    const double xs = column_of(longitude(x, w_dst), w_src);
    const double f = std::floor(xs);
    const double a = xs - f;
    const int i0 = wrap_column(static_cast<int>(f), w_src);
    const int i1 = wrap_column(i0 + 1, w_src);
    out[x] = (1.0 - a) * values[i0] + a * values[i1];
  }
  return out;
}

}  // namespace pagc::geometry
