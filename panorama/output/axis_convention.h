#pragma once
// The one axis convention of every 3D output (point cloud, depth mesh, room mesh, room numbers):
// the camera frame of docs/spec/GEOMETRY.md §1.2, written as a comment line into each PLY/OBJ header so a
// file explains itself. Viewers that assume y up show the room upside down; flip y (or rotate
// 180° about x) to view it upright.
namespace pagc::output {

inline constexpr const char* kAxisConvention =
    "pagc axes: metres, camera at the origin, x right, y DOWN (floor at y = +camera height), z forward "
    "(the panorama's centre column, theta = 0); right-handed (docs/spec/GEOMETRY.md 1.2)";

}  // namespace pagc::output
