#pragma once
// A triangle mesh with vertex colours as a binary little-endian PLY (viewers: MeshLab, Blender,
// CloudCompare). Texture coordinates are not written (PLY has no agreed per-corner uv).
//
// Layout: "ply", "format binary_little_endian 1.0", the given comment lines, "element vertex N"
// with float x, y, z and uchar red, green, blue, "element face F" with "property list uchar int
// vertex_indices", "end_header\n", N × 15 bytes, then F × 13 bytes (count 3, three int32).
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/geometry/triangle_mesh.h"

namespace pagc::output {

// mesh.colours must have one entry per position. Throws Error(InvalidArgument) otherwise, or on
// a face index out of range.
std::vector<uint8_t> encode_mesh_ply(const geometry::TriangleMesh& mesh, const std::vector<std::string>& comments);
// Atomic (atomic_file.h).
void write_mesh_ply(const std::string& path, const geometry::TriangleMesh& mesh,
                    const std::vector<std::string>& comments);

}  // namespace pagc::output
