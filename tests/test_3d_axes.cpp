// One axis convention for every 3D output (panorama/output/axis_convention.h): the analytic box
// room of docs/spec/GEOMETRY.md §4.1 (x ∈ [−1.2, 2.8], z ∈ [−1.9, 3.1], floor 1.5 m below the camera,
// ceiling 1.3 m above) is rendered to depth, written as the point cloud, the depth mesh (PLY and
// OBJ) and the room mesh (OBJ), and read back from the files with plain parsers. Every file
// must put the floor at y = +1.5 (y down), the wall seen at θ = +90° at x = +2.8 (x right, not
// mirrored), the wall straight ahead (θ = 0, the centre column) at z = +3.1 and the one behind
// at z = −1.9, walls on planes (not on a sphere), and say so in its header.
// pagc-sanitize: file writers
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/conventions.h"
#include "panorama/output/axis_convention.h"
#include "panorama/output/depth_mesh.h"
#include "panorama/output/mesh_obj.h"
#include "panorama/output/mesh_ply.h"
#include "panorama/output/point_cloud_ply.h"
#include "panorama/output/room_mesh_obj.h"
#include "read_file.h"

namespace fs = std::filesystem;
using namespace pagc;
using namespace pagc::geometry;

namespace {

constexpr int W = 256, H = 128;

struct Points {
  std::string header;
  std::vector<Eigen::Vector3f> v;
};

// The vertex element of a binary PLY whose vertex is float x, y, z + 3 uchar.
Points read_ply_vertices(const std::string& path) {
  const std::string b = test::read_file(path);
  Points out;
  const size_t end = b.find("end_header\n") + 11;
  out.header = b.substr(0, end);
  const size_t at = out.header.find("element vertex ");
  const long n = std::stol(out.header.substr(at + 15));
  for (long i = 0; i < n; ++i) {
    float xyz[3];
    std::memcpy(xyz, b.data() + end + 15 * i, 12);
    out.v.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return out;
}

Points read_obj_vertices(const std::string& path) {
  Points out;
  std::istringstream in(test::read_file(path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) out.header += line + "\n";
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    float x, y, z;
    ls >> x >> y >> z;
    out.v.emplace_back(x, y, z);
  }
  return out;
}

// Checks one file's vertices against the box; `grid`: vertex i is pixel i (row-major, stride 1).
void check_box(const Points& p, bool grid, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_NE(p.header.find("x right, y DOWN"), std::string::npos) << p.header;
  EXPECT_NE(p.header.find("z forward"), std::string::npos) << p.header;
  const AnalyticRoom box = box_room();
  const double tol = 3e-6;  // float32 positions of metres
  // Every vertex lies on one of the six planes of the box and inside it.
  int off = 0;
  for (const auto& v : p.v) {
    const double d = std::min({std::abs(v.y() - 1.5), std::abs(v.y() + 1.3), std::abs(v.x() + 1.2),
                               std::abs(v.x() - 2.8), std::abs(v.z() + 1.9), std::abs(v.z() - 3.1)});
    off += d > tol || v.x() < -1.2 - tol || v.x() > 2.8 + tol || v.z() < -1.9 - tol || v.z() > 3.1 + tol ||
           v.y() < -1.3 - tol || v.y() > 1.5 + tol;
  }
  EXPECT_EQ(off, 0);
  if (!grid) return;
  const auto at = [&](int x, int y) { return p.v[static_cast<size_t>(y) * W + x]; };
  // Bottom row: the floor, y = +h_c (y points down).
  for (int x = 0; x < W; x += 37) EXPECT_NEAR(at(x, H - 1).y(), box.h_c, tol) << x;
  // Top row: the ceiling, y = −h_u.
  for (int x = 0; x < W; x += 37) EXPECT_NEAR(at(x, 0).y(), -box.h_u, tol) << x;
  // Horizon row, θ = +90° (column 3W/4): the right wall x = +2.8, not the left one at −1.2.
  const int row = H / 2;
  EXPECT_NEAR(at(3 * W / 4, row).x(), 2.8, tol);
  EXPECT_NEAR(at(W / 4, row).x(), -1.2, tol);  // θ = −90°
  EXPECT_NEAR(at(W / 2, row).z(), 3.1, tol);   // θ ≈ 0: straight ahead
  EXPECT_NEAR(at(0, row).z(), -1.9, tol);      // θ ≈ −180°: behind, by the seam
  // Not spherical: along the right wall's row of pixels the depth changes, x does not.
  EXPECT_GT(at(3 * W / 4 + 10, row).norm() - at(3 * W / 4, row).norm(), 0.01f);
  EXPECT_NEAR(at(3 * W / 4 + 10, row).x(), 2.8, tol);
}

}  // namespace

TEST(AxisConvention, EveryThreeDOutputPlacesTheBoxRoomTheSameWay) {
  const AnalyticRoom box = box_room();
  const PrismDepth pd = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  const std::vector<float> depth(pd.depth.begin(), pd.depth.end());
  RgbImage im;
  im.width = W;
  im.height = H;
  im.rgb.assign(3 * W * H, 128);
  const std::string dir = (fs::temp_directory_path() / ("pagc_axes_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);

  output::write_point_cloud_ply(dir + "/points.ply", depth, im);
  check_box(read_ply_vertices(dir + "/points.ply"), true, "points.ply");

  output::DepthMeshOptions mo;  // stride 1: vertex i is pixel i, the two poles last
  const TriangleMesh mesh = output::build_depth_mesh(depth, im, mo);
  const std::vector<std::string> comments = {"test", output::kAxisConvention};
  output::write_mesh_ply(dir + "/mesh.ply", mesh, comments);
  output::write_mesh_obj(dir + "/mesh.obj", dir + "/mesh.mtl", "texture.png", mesh, comments);
  for (const char* f : {"mesh.ply", "mesh.obj"}) {
    Points p = std::string(f).find(".ply") != std::string::npos ? read_ply_vertices(dir + "/" + f)
                                                                  : read_obj_vertices(dir + "/" + f);
    ASSERT_EQ(p.v.size(), static_cast<size_t>(W * H + 2)) << f;
    const Eigen::Vector3f top = p.v[W * H], bottom = p.v[W * H + 1];
    EXPECT_LT(top.y(), 0.0f) << f;  // the zenith pole is up: y < 0
    EXPECT_GT(bottom.y(), 0.0f) << f;
    p.v.resize(W * H);
    check_box(p, true, f);
  }

  output::write_room_mesh_obj(dir + "/room.obj", dir + "/room.mtl", "texture.png", box.plan, box.h_c, box.h_u);
  const Points room = read_obj_vertices(dir + "/room.obj");
  check_box(room, false, "room.obj");
  // The corner in front on the right, on the floor: (+2.8, +1.5, +3.1), exactly a vertex.
  double best = 1e9;
  for (const auto& v : room.v) best = std::min(best, (v.cast<double>() - Eigen::Vector3d(2.8, 1.5, 3.1)).norm());
  EXPECT_LT(best, 1e-6);
  fs::remove_all(dir);
}
