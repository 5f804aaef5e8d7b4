#include "panorama/output/mesh_ply.h"

#include <cstring>

#include "base/error.h"
#include "base/atomic_file.h"

namespace pagc::output {

namespace {

void put_u32(uint8_t*& p, uint32_t b) {
  for (int i = 0; i < 4; ++i) *p++ = static_cast<uint8_t>(b >> (8 * i));
}
void put_f32(uint8_t*& p, float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  put_u32(p, b);
}

}  // namespace

std::vector<uint8_t> encode_mesh_ply(const geometry::TriangleMesh& mesh, const std::vector<std::string>& comments) {
  const size_t n = mesh.positions.size();
  if (mesh.colours.size() != n)
    throw Error(ErrorKind::InvalidArgument, "mesh PLY: " + std::to_string(mesh.colours.size()) + " colours for " +
                                                std::to_string(n) + " vertices");
  for (const auto& f : mesh.faces)
    for (int32_t v : f.v)
      if (v < 0 || static_cast<size_t>(v) >= n)
        throw Error(ErrorKind::InvalidArgument, "mesh PLY: face index " + std::to_string(v) + " out of range");
  std::string header = "ply\nformat binary_little_endian 1.0\n";
  for (const auto& c : comments) header += "comment " + c + "\n";
  header += "element vertex " + std::to_string(n) +
            "\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face " + std::to_string(mesh.faces.size()) +
            "\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<uint8_t> out(header.size() + n * 15 + mesh.faces.size() * 13);
  std::memcpy(out.data(), header.data(), header.size());
  uint8_t* p = out.data() + header.size();
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) put_f32(p, mesh.positions[i][c]);
    for (int c = 0; c < 3; ++c) *p++ = mesh.colours[i][c];
  }
  for (const auto& f : mesh.faces) {
    *p++ = 3;
    for (int32_t v : f.v) put_u32(p, static_cast<uint32_t>(v));
  }
  return out;
}

void write_mesh_ply(const std::string& path, const geometry::TriangleMesh& mesh,
                    const std::vector<std::string>& comments) {
  write_file_atomic(path, encode_mesh_ply(mesh, comments));
}

}  // namespace pagc::output
