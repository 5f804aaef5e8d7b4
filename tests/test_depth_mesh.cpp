// The depth mesh (panorama/output/depth_mesh.h) and its PLY / OBJ writers (mesh_ply.h,
// mesh_obj.h) on rendered depth of the analytic box room (docs/spec/GEOMETRY.md §4.1) and on a depth map
// with a known jump: topology (closed seam, pole caps, watertight), winding, positions, the
// depth-jump rule, the pole masks and the files read back. Host only.
// pagc-sanitize: host geometry and file writers
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Geometry>

#include "base/error.h"
#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/conventions.h"
#include "panorama/output/depth_mesh.h"
#include "panorama/output/mesh_obj.h"
#include "panorama/output/mesh_ply.h"
#include "read_file.h"

namespace fs = std::filesystem;
using namespace pagc;
using namespace pagc::geometry;
using namespace pagc::output;

namespace {

constexpr int W = 128, H = 64;

std::vector<float> box_depth() {
  const AnalyticRoom box = box_room();
  const PrismDepth d = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  return std::vector<float>(d.depth.begin(), d.depth.end());
}

RgbImage pattern_image() {
  RgbImage im;
  im.width = W;
  im.height = H;
  im.rgb.resize(3 * W * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      uint8_t* p = &im.rgb[3 * (y * W + x)];
      p[0] = static_cast<uint8_t>(2 * x);
      p[1] = static_cast<uint8_t>(4 * y);
      p[2] = 7;
    }
  return im;
}

// Each undirected edge → how many faces use it.
std::map<std::pair<int, int>, int> edge_uses(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : m.faces)
    for (int c = 0; c < 3; ++c) {
      const int a = f.v[c], b = f.v[(c + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  return uses;
}

Eigen::Vector3d normal(const TriangleMesh& m, const TriangleMesh::Face& f) {
  const Eigen::Vector3d a = m.positions[f.v[0]].cast<double>(), b = m.positions[f.v[1]].cast<double>(),
                        c = m.positions[f.v[2]].cast<double>();
  return (b - a).cross(c - a);
}

Eigen::Vector3d centroid(const TriangleMesh& m, const TriangleMesh::Face& f) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int v : f.v) s += m.positions[v].cast<double>();
  return s / 3.0;
}

}  // namespace

TEST(DepthMesh, BoxRoomIsClosedWoundTowardTheCameraAndOnItsPlanes) {
  const AnalyticRoom box = box_room();
  const TriangleMesh m = build_depth_mesh(box_depth(), pattern_image());
  // Every pixel is a vertex, plus the two poles; every cell gives two faces (seam included) and
  // each pole a fan of W: the box has no depth jump, so nothing is dropped.
  ASSERT_EQ(m.positions.size(), static_cast<size_t>(W * H + 2));
  EXPECT_EQ(m.faces.size(), static_cast<size_t>(2 * W * (H - 1) + 2 * W));
  // Watertight: every edge is shared by exactly two faces (the seam and the poles closed).
  int open = 0;
  for (const auto& [e, n] : edge_uses(m)) open += n != 2;
  EXPECT_EQ(open, 0);
  // Counter-clockwise seen from the camera: every normal points back toward the origin.
  int away = 0;
  for (const auto& f : m.faces) away += normal(m, f).dot(centroid(m, f)) >= 0.0;
  EXPECT_EQ(away, 0);
  // Vertices in row-major pixel order at D·d(θ, φ): the floor pixels at y = +1.5, the ceiling at
  // −1.3, the walls on x = −1.2, 2.8 or z = −1.9, 3.1 (float32 storage: 2e-6 m).
  const PrismDepth d = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  int off = 0;
  for (int i = 0; i < W * H; ++i) {
    const Eigen::Vector3f& p = m.positions[i];
    switch (d.label[i]) {
      case SurfaceLabel::Floor: off += std::abs(p.y() - 1.5f) > 2e-6f; break;
      case SurfaceLabel::Ceiling: off += std::abs(p.y() + 1.3f) > 2e-6f; break;
      case SurfaceLabel::Wall: {
        const float e = std::min({std::abs(p.x() + 1.2f), std::abs(p.x() - 2.8f), std::abs(p.z() + 1.9f),
                                  std::abs(p.z() - 3.1f)});
        off += e > 2e-6f;
        break;
      }
    }
  }
  EXPECT_EQ(off, 0);
  // Poles on the axis at the mean depth of the outermost rows: near ±h (the rows are π/(2H) off).
  const Eigen::Vector3f top = m.positions[W * H], bottom = m.positions[W * H + 1];
  EXPECT_EQ(top.x(), 0.0f);
  EXPECT_EQ(top.z(), 0.0f);
  EXPECT_NEAR(top.y(), -1.3, 0.002);
  EXPECT_NEAR(bottom.y(), 1.5, 0.002);
  // Colours: the image's pixel.
  EXPECT_EQ(m.colours[5 * W + 9], (std::array<uint8_t, 3>{18, 20, 7}));
}

TEST(DepthMesh, SeamAndPoleTextureCoordinates) {
  const TriangleMesh m = build_depth_mesh(box_depth(), pattern_image());
  // Faces touching column 0 and column W−1 join across the seam with u > 1 for column 0.
  int seam = 0, wrong = 0, pole = 0;
  for (const auto& f : m.faces) {
    bool has_first = false, has_last = false;
    for (int v : f.v) {
      if (v >= W * H) continue;
      has_first |= v % W == 0;
      has_last |= v % W == W - 1;
    }
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2f uv = m.uvs[f.t[c]];
      if (f.v[c] >= W * H) {  // a pole corner: v at the texture's top or bottom edge
        ++pole;
        wrong += !(uv.y() == 1.0f || uv.y() == 0.0f);
        continue;
      }
      const int x = f.v[c] % W, y = f.v[c] / W;
      const float want_u = (has_first && has_last && x == 0) ? (W + 0.5f) / W : (x + 0.5f) / W;
      wrong += std::abs(uv.x() - want_u) > 1e-6f || std::abs(uv.y() - (1.0f - (y + 0.5f) / H)) > 1e-6f;
    }
    seam += has_first && has_last;
  }
  EXPECT_EQ(seam, 2 * (H - 1) + 2);  // the seam's cells plus one fan triangle per pole
  EXPECT_EQ(pole, 2 * W);
  EXPECT_EQ(wrong, 0);
}

TEST(DepthMesh, FacesAcrossADepthJumpAreDropped) {
  // A sphere of 2 m with a patch at 4 m (columns 40..59, rows 20..39): a jump of 2 m where the
  // angular step is 2.8°, far above k = 10 steps; the patch itself is kept.
  std::vector<float> depth(W * H, 2.0f);
  for (int y = 20; y < 40; ++y)
    for (int x = 40; x < 60; ++x) depth[y * W + x] = 4.0f;
  const TriangleMesh m = build_depth_mesh(depth, pattern_image());
  int across = 0, far = 0;
  for (const auto& f : m.faces) {
    int n_far = 0;
    for (int v : f.v) n_far += m.positions[v].norm() > 3.0f;
    across += n_far == 1 || n_far == 2;
    far += n_far == 3;
  }
  EXPECT_EQ(across, 0);
  EXPECT_EQ(far, 2 * 19 * 19);  // the patch's inner cells
  // The 4·19 side cells around the patch lose both faces; of the 4 corner cells, the diagonal
  // (x+1, y)–(x, y+1) keeps one face in the top-left and bottom-right ones: 152 + 6 dropped.
  EXPECT_EQ(m.faces.size(), static_cast<size_t>(2 * W * (H - 1) + 2 * W - (2 * 4 * 19 + 6)));
  // With an unbounded threshold only invalid vertices remove faces: everything is kept.
  DepthMeshOptions all;
  all.max_edge_stretch = std::numeric_limits<double>::infinity();
  EXPECT_EQ(build_depth_mesh(depth, pattern_image(), all).faces.size(), static_cast<size_t>(2 * W * H));
}

TEST(DepthMesh, PoleMasksStrideAndInvalidPixels) {
  std::vector<float> depth = box_depth();
  depth[10 * W + 10] = std::numeric_limits<float>::quiet_NaN();
  depth[11 * W + 10] = 0.0f;
  DepthMeshOptions o;
  o.mask.nadir_deg = 30.0;
  o.mask.zenith_deg = 10.0;
  const TriangleMesh m = build_depth_mesh(depth, pattern_image(), o);
  // Rows whose φ is within 30° of the nadir or 10° of the zenith are gone, and so are both caps.
  int kept_rows = 0;
  for (int y = 0; y < H; ++y) kept_rows += !o.mask.masks(latitude(y, H));
  // Rows are 2.8125° apart from 1.40625° off the pole: 30° masks 11 rows (the 11th centre at
  // 29.53°), 10° masks 4 (the 4th at 9.84°).
  EXPECT_EQ(kept_rows, H - 11 - 4);
  EXPECT_EQ(m.positions.size(), static_cast<size_t>(kept_rows * W - 2));
  for (const auto& p : m.positions) {
    const double phi = std::asin(p.cast<double>().normalized().y());
    EXPECT_GE(kPi / 2 - phi, 30.0 * kPi / 180.0 - 1e-6);
    EXPECT_GE(phi + kPi / 2, 10.0 * kPi / 180.0 - 1e-6);
  }
  // The two bad pixels (stacked in column 10) remove the 2 + 2 + 2 faces around each … 10 in all
  // (the six faces of a vertex, sharing two between them), and the open rows leave boundaries.
  EXPECT_EQ(m.faces.size(), static_cast<size_t>(2 * W * (kept_rows - 1) - 10));
  // Stride 4: a 32 × 16 grid.
  DepthMeshOptions s4;
  s4.stride = 4;
  const TriangleMesh m4 = build_depth_mesh(box_depth(), pattern_image(), s4);
  EXPECT_EQ(m4.positions.size(), static_cast<size_t>(32 * 16 + 2));
  EXPECT_EQ(m4.faces.size(), static_cast<size_t>(2 * 32 * 15 + 2 * 32));
  // Bad options and sizes.
  DepthMeshOptions bad;
  bad.stride = 0;
  EXPECT_THROW(build_depth_mesh(box_depth(), pattern_image(), bad), Error);
  EXPECT_THROW(build_depth_mesh(std::vector<float>(10, 1.0f), pattern_image()), Error);
}

TEST(DepthMesh, PlyAndObjReadBack) {
  const TriangleMesh m = build_depth_mesh(box_depth(), pattern_image(), DepthMeshOptions{4});
  const std::string dir = (fs::temp_directory_path() / ("pagc_mesh_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  const std::string ply = dir + "/m.ply", obj = dir + "/m.obj", mtl = dir + "/m.mtl";
  write_mesh_ply(ply, m, {"hello"});
  write_mesh_obj(obj, mtl, "m.texture.png", m, {"axes line"});
  // PLY: header counts, then the binary body at the stated sizes; a vertex and a face read back.
  const std::string bytes = test::read_file(ply);
  const size_t end = bytes.find("end_header\n") + 11;
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("comment hello\n"), std::string::npos);
  EXPECT_NE(header.find("element vertex " + std::to_string(m.positions.size()) + "\n"), std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\n"),
            std::string::npos);
  ASSERT_EQ(bytes.size(), end + 15 * m.positions.size() + 13 * m.faces.size());
  float xyz[3];
  std::memcpy(xyz, bytes.data() + end + 15 * 7, 12);
  EXPECT_EQ(Eigen::Vector3f(xyz[0], xyz[1], xyz[2]), m.positions[7]);
  const size_t f0 = end + 15 * m.positions.size() + 13 * 5;
  int32_t idx[3];
  EXPECT_EQ(static_cast<uint8_t>(bytes[f0]), 3);
  std::memcpy(idx, bytes.data() + f0 + 1, 12);
  EXPECT_EQ((std::array<int32_t, 3>{idx[0], idx[1], idx[2]}), m.faces[5].v);
  // OBJ: counts of v / vt / f lines, 1-based indices, positions exact (shortest float text).
  std::istringstream in(test::read_file(obj));
  size_t nv = 0, nt = 0, nf = 0;
  bool mtllib = false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "mtllib") mtllib = line == "mtllib m.mtl";
    if (tag == "v") {
      float x, y, z;
      ls >> x >> y >> z;
      EXPECT_EQ(Eigen::Vector3f(x, y, z), m.positions[nv]) << nv;
      ++nv;
    }
    if (tag == "vt") ++nt;
    if (tag == "f") {
      std::string c[3];
      ls >> c[0] >> c[1] >> c[2];
      if (nf == 0)
        for (int k = 0; k < 3; ++k)
          EXPECT_EQ(c[k], std::to_string(m.faces[0].v[k] + 1) + "/" + std::to_string(m.faces[0].t[k] + 1));
      ++nf;
    }
  }
  EXPECT_TRUE(mtllib);
  EXPECT_EQ(nv, m.positions.size());
  EXPECT_EQ(nt, m.uvs.size());
  EXPECT_EQ(nf, m.faces.size());
  EXPECT_EQ(test::read_file(obj).rfind("# axes line\n", 0), 0u);
  EXPECT_NE(test::read_file(mtl).find("map_Kd m.texture.png\n"), std::string::npos);
  fs::remove_all(dir);
}
