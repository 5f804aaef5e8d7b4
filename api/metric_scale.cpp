#include "api/metric_scale.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "base/error.h"

namespace pagc {

namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void scale(std::vector<float>& v, double s) {
  for (float& x : v) x = static_cast<float>(static_cast<double>(x) * s);
}

void scale(std::optional<double>& v, double s) {
  if (v) *v *= s;
}

}  // namespace

double metric_scale_factor(double estimated_m, double known_m) {
  if (!(std::isfinite(known_m) && known_m > 0.0))
    throw Error(ErrorKind::InvalidArgument, "camera height " + number(known_m) + " m: must be a finite number > 0");
  if (!(std::isfinite(estimated_m) && estimated_m > 0.0))
    throw Error(ErrorKind::InvalidArgument,
                "--camera-height " + number(known_m) +
                    ": the estimated camera height is undefined for this image (no pose decoder and too few "
                    "valid floor-boundary columns), so there is no scale to correct");
  return known_m / estimated_m;
}

void apply_metric_scale(Result& r, double s) {
  scale(r.predicted_depth, s);
  scale(r.fused_depth, s);
  scale(r.background_depth, s);
  r.camera_height *= s;
  r.ceiling_distance *= s;
  scale(r.pose_camera_height, s);
  scale(r.pose_ceiling_distance, s);
  scale(r.geometric_camera_height, s);
  scale(r.geometric_ceiling_distance, s);
}

}  // namespace pagc
