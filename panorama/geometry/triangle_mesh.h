#pragma once
// A triangle mesh as the 3D writers take it: positions (metres, camera frame of docs/spec/GEOMETRY.md
// §1.2: x right, y down, z forward), optional per-position colours, and texture coordinates
// indexed separately per face corner (as OBJ does), so a vertex on the panorama's seam or at a
// pole keeps one position but gets a texture coordinate per side.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace pagc::geometry {

struct TriangleMesh {
  struct Face {
    std::array<int32_t, 3> v;  // into positions
    std::array<int32_t, 3> t;  // into uvs (−1: none)
  };
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<uint8_t, 3>> colours;  // empty or one per position (RGB)
  std::vector<Eigen::Vector2f> uvs;             // texture (u right, v up, [0, 1] over the panorama)
  std::vector<Face> faces;                      // counter-clockwise seen from the front side
};

}  // namespace pagc::geometry
