#include "panorama/output/mesh_obj.h"

#include <charconv>
#include <filesystem>

#include "base/error.h"
#include "base/atomic_file.h"

namespace pagc::output {

namespace {

// Shortest text that reads back to the same float ("%.6g" would lose bits; to_chars is exact).
void append(std::string& s, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}
void append(std::string& s, int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace

std::string encode_mesh_obj(const geometry::TriangleMesh& mesh, const std::string& mtl_name,
                            const std::vector<std::string>& comments) {
  const int64_t nv = static_cast<int64_t>(mesh.positions.size()), nt = static_cast<int64_t>(mesh.uvs.size());
  for (const auto& f : mesh.faces)
    for (int c = 0; c < 3; ++c) {
      if (f.v[c] < 0 || f.v[c] >= nv)
        throw Error(ErrorKind::InvalidArgument, "mesh OBJ: vertex index " + std::to_string(f.v[c]) + " out of range");
      if (f.t[c] < 0 || f.t[c] >= nt)
        throw Error(ErrorKind::InvalidArgument,
                    "mesh OBJ: texture index " + std::to_string(f.t[c]) + " out of range (every face needs one)");
    }
  std::string s;
  s.reserve(static_cast<size_t>(nv) * 32 + static_cast<size_t>(nt) * 20 + mesh.faces.size() * 40 + 1024);
  for (const auto& c : comments) s += "# " + c + "\n";
  s += "mtllib " + mtl_name + "\nusemtl panorama\n";
  for (const auto& p : mesh.positions) {
    s += "v ";
    append(s, p.x());
    s += ' ';
    append(s, p.y());
    s += ' ';
    append(s, p.z());
    s += '\n';
  }
  for (const auto& t : mesh.uvs) {
    s += "vt ";
    append(s, t.x());
    s += ' ';
    append(s, t.y());
    s += '\n';
  }
  for (const auto& f : mesh.faces) {
    s += 'f';
    for (int c = 0; c < 3; ++c) {
      s += ' ';
      append(s, static_cast<int64_t>(f.v[c]) + 1);
      s += '/';
      append(s, static_cast<int64_t>(f.t[c]) + 1);
    }
    s += '\n';
  }
  return s;
}

std::string encode_mesh_mtl(const std::string& texture_file) {
  return "# pagc: the panorama as an unlit texture\n"
         "newmtl panorama\n"
         "Ka 1 1 1\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 0\n"
         "map_Kd " + texture_file + "\n";
}

void write_mesh_obj(const std::string& obj_path, const std::string& mtl_path, const std::string& texture_file,
                    const geometry::TriangleMesh& mesh, const std::vector<std::string>& comments) {
  const std::string mtl_name = std::filesystem::path(mtl_path).filename().string();
  const std::string obj = encode_mesh_obj(mesh, mtl_name, comments);
  write_file_atomic(mtl_path, encode_mesh_mtl(texture_file));
  write_file_atomic(obj_path, obj);
}

}  // namespace pagc::output
