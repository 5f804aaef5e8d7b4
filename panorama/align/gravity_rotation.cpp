#include "panorama/align/gravity_rotation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace pagc::align {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

Eigen::Matrix3d rotation_from_pitch_roll(double pitch_deg, double roll_deg) {
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return rx * rz;
}

void pitch_roll_from_down(const Eigen::Vector3d& down, double* pitch_deg, double* roll_deg) {
  const Eigen::Vector3d g = down.normalized();
  *pitch_deg = std::asin(std::clamp(-g.z(), -1.0, 1.0)) / kDeg;
  *roll_deg = std::atan2(g.x(), g.y()) / kDeg;
}

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool axial) {
  double c = a.normalized().dot(b.normalized());
  if (axial) c = std::abs(c);
  // atan2 of |a×b| and a·b keeps precision near 0° where acos does not.
  const double s = a.normalized().cross(b.normalized()).norm();
  return std::atan2(s, c) / kDeg;
}

}  // namespace pagc::align
