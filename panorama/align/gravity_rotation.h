#pragma once
// The rotation that levels a panorama, and its pitch/roll (docs/ALIGN.md).
//
// Frames: both use the camera axes of docs/spec/GEOMETRY.md §1.2 / output/axis_convention.h (x right,
// y down, z forward). The PHOTO frame is the camera as it was held; the UPRIGHT frame has y along
// gravity (down) and keeps the photo's heading (yaw is never changed). R maps photo directions
// to upright directions: d_upright = R · d_photo, and the upright panorama's pixel with ray d
// shows the photo's pixel with ray Rᵀ·d.
//
// Pitch and roll follow Google's Photo Sphere XMP (GPano PosePitchDegrees / PoseRollDegrees):
//   pitch  elevation of the photo's centre direction (+z) above the horizon, degrees, +up;
//   roll   positive when the horizon turns counter-clockwise in the image (the camera rolled
//          clockwise about its forward axis, seen from behind).
//   R = Rx(pitch) · Rz(roll), with Rx(a) = [1 0 0; 0 c −s; 0 s c], Rz(a) = [c −s 0; s c 0; 0 0 1].
// Gravity (down) in the photo frame is g = Rᵀ·(0,1,0) = (sin r cos p, cos r cos p, −sin p).
#include <Eigen/Core>
#include <string>

namespace pagc::align {

Eigen::Matrix3d rotation_from_pitch_roll(double pitch_deg, double roll_deg);
// The rotation taking the unit photo-frame gravity direction `down` to (0,1,0), as pitch/roll
// (no yaw): pitch = asin(−g_z), roll = atan2(g_x, g_y).
void pitch_roll_from_down(const Eigen::Vector3d& down, double* pitch_deg, double* roll_deg);
// Angle between two directions, degrees (sign-insensitive when `axial`).
double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool axial = false);

// What levelled a panorama, as `pagc align` prints it and summary.json's "alignment" stores it.
struct Alignment {
  std::string source = "none";  // "xmp" | "vanishing-point" | "none"
  double pitch_deg = 0.0, roll_deg = 0.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // photo → upright
  int segments = 0;            // line segments that voted for the vertical (vanishing-point)
  int segments_detected = 0;   // all segments LSD found in the perspective views
  double residual_deg = 0.0;   // RMS angle of the voting segments' great circles to the vertical
  std::string note;            // why the source is what it is (e.g. no XMP pose, too few lines)
  bool identity() const { return source == "none"; }
};

}  // namespace pagc::align
