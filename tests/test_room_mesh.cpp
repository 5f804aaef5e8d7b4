// The room mesh of a layout (panorama/geometry/room_mesh.h, output/room_mesh_obj.h) on the
// analytic rooms of docs/spec/GEOMETRY.md §4.1: closed, wound inward (signed volume = −room volume), every
// vertex on the room's planes, texture coordinates that are the vertices' own (θ, φ) and a
// linear interpolation inside each face that stays close to the true equirectangular mapping.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "base/error.h"
#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/conventions.h"
#include "panorama/geometry/room_mesh.h"
#include "panorama/output/room_mesh_obj.h"

namespace fs = std::filesystem;
using namespace pagc;
using namespace pagc::geometry;

namespace {

struct MeshStats {
  int open_edges = 0;
  double signed_volume = 0;  // Σ a·(b×c)/6: −volume for inward normals
  double worst_plane = 0;    // distance of a vertex from the nearest room plane
  double worst_vertex_uv = 0;  // |uv − (θ, φ) of the vertex| (texture units), seam/pole corners excepted
  double worst_interp_deg = 0; // angle between a face's centroid and where its mean uv looks, no pole corner
  double worst_u_span = 0;
};

MeshStats stats(const TriangleMesh& m, const AnalyticRoom& room) {
  MeshStats s;
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : m.faces)
    for (int c = 0; c < 3; ++c) {
      const int a = f.v[c], b = f.v[(c + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : uses) s.open_edges += n != 2;
  const int np = static_cast<int>(room.plan.size());
  for (const auto& p32 : m.positions) {
    const Eigen::Vector3d p = p32.cast<double>();
    double d = std::min(std::abs(p.y() - room.h_c), std::abs(p.y() + room.h_u));
    for (int k = 0; k < np; ++k) {  // distance to wall segment k in the floor plan
      const Eigen::Vector2d a = room.plan[k], b = room.plan[(k + 1) % np], q(p.x(), p.z());
      const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      d = std::min(d, (a + t * (b - a) - q).norm());
    }
    s.worst_plane = std::max(s.worst_plane, d);
  }
  for (const auto& f : m.faces) {
    Eigen::Vector3d v[3];
    for (int c = 0; c < 3; ++c) v[c] = m.positions[f.v[c]].cast<double>();
    s.signed_volume += v[0].dot(v[1].cross(v[2])) / 6.0;
    bool pole = false;
    float umin = 2, umax = -1;
    Eigen::Vector2d uv_mean = Eigen::Vector2d::Zero();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d uv = m.uvs[f.t[c]].cast<double>();
      uv_mean += uv / 3.0;
      umin = std::min<float>(umin, uv.x());
      umax = std::max<float>(umax, uv.x());
      if (v[c].x() == 0 && v[c].z() == 0) {
        pole = true;
        continue;
      }
      double theta, phi;
      direction_to_angles(v[c], &theta, &phi);
      const double u = (theta + kPi) / (2 * kPi), vv = 0.5 - phi / kPi;
      double du = std::abs(uv.x() - u);
      if (v[c].x() == 0 && v[c].z() < 0) du = std::min(du, std::abs(du - 1.0));  // the seam: u = 0 or 1
      s.worst_vertex_uv = std::max({s.worst_vertex_uv, du, std::abs(uv.y() - vv)});
    }
    s.worst_u_span = std::max<double>(s.worst_u_span, umax - umin);
    const Eigen::Vector3d centre = (v[0] + v[1] + v[2]) / 3.0;
    // Near a pole u changes fast with position, and no linear interpolation follows it: faces
    // within 10° of the zenith / nadir are measured on their own.
    const double to_pole = std::acos(std::min(1.0, std::abs(centre.normalized().y()))) * 180.0 / kPi;
    if (pole || to_pole < 10.0) continue;
    const Eigen::Vector3d seen = ray_direction(2 * kPi * uv_mean.x() - kPi, kPi * (0.5 - uv_mean.y()));
    s.worst_interp_deg =
        std::max(s.worst_interp_deg, std::atan2(centre.normalized().cross(seen).norm(), centre.normalized().dot(seen)) *
                                         180.0 / kPi);
  }
  return s;
}

}  // namespace

TEST(RoomMesh, BoxIsClosedInwardOnItsPlanesAndTexturedByItsAngles) {
  const AnalyticRoom box = box_room();
  const TriangleMesh m = build_room_mesh(box.plan, box.h_c, box.h_u);
  const MeshStats s = stats(m, box);
  EXPECT_EQ(s.open_edges, 0);
  EXPECT_NEAR(s.signed_volume, -4.0 * 5.0 * 2.8, 1e-3);  // float32 positions
  EXPECT_LT(s.worst_plane, 2e-6);
  EXPECT_LT(s.worst_vertex_uv, 1e-6);
  EXPECT_LT(s.worst_u_span, 0.5);  // nothing is stretched across the seam
  // Pieces under 3°: the mean uv of a face looks within 0.5° of its centroid.
  EXPECT_LT(s.worst_interp_deg, 0.5);
  std::printf("[room mesh] box: %zu vertices, %zu faces, worst centroid-vs-uv %.3f deg\n", m.positions.size(),
              m.faces.size(), s.worst_interp_deg);
  // The nadir and zenith are vertices (pole corners take their face's u).
  int poles = 0;
  for (const auto& p : m.positions) poles += p.x() == 0 && p.z() == 0;
  EXPECT_EQ(poles, 2);
}

TEST(RoomMesh, LShapedAndYawedRoomsAreClosedWithTheirVolumes) {
  for (const AnalyticRoom& room : {l_room(), box_room_yawed(30.0 * kPi / 180.0), box_room_yawed(kPi)}) {
    const TriangleMesh m = build_room_mesh(room.plan, room.h_c, room.h_u);
    const MeshStats s = stats(m, room);
    const double volume = std::abs(signed_area(room.plan)) * (room.h_c + room.h_u);
    EXPECT_EQ(s.open_edges, 0);
    EXPECT_NEAR(s.signed_volume, -volume, 2e-3) << volume;
    EXPECT_LT(s.worst_plane, 3e-6);
    EXPECT_LT(s.worst_vertex_uv, 1e-6);
    EXPECT_LT(s.worst_u_span, 0.5);
    EXPECT_LT(s.worst_interp_deg, 0.5);
  }
  // Reversed vertex order: the same room, still inward.
  const AnalyticRoom l = l_room();
  AnalyticRoom rev = l;
  rev.plan.assign(l.plan.rbegin(), l.plan.rend());
  EXPECT_NEAR(stats(build_room_mesh(rev.plan, rev.h_c, rev.h_u), rev).signed_volume, -27.0 * 2.7, 2e-3);
}

TEST(RoomMesh, EarClippingAndBadInput) {
  const auto tris = triangulate_polygon_indices(l_room().plan);
  EXPECT_EQ(tris.size(), 4u);  // n − 2
  double area = 0;
  const FloorPlan& p = l_room().plan;
  for (const auto& t : tris) {
    const double a = 0.5 * ((p[t[1]] - p[t[0]]).x() * (p[t[2]] - p[t[0]]).y() -
                            (p[t[1]] - p[t[0]]).y() * (p[t[2]] - p[t[0]]).x());
    EXPECT_GT(a, 0);  // counter-clockwise in (x, z)
    area += a;
  }
  EXPECT_NEAR(area, 27.0, 1e-12);
  EXPECT_THROW(build_room_mesh({{0, 0}, {1, 0}}, 1.5, 1.3), Error);
  EXPECT_THROW(build_room_mesh(box_room().plan, 0.0, 1.3), Error);
  // A bow tie is not simple: refused with a clear message.
  try {
    triangulate_polygon_indices({{-1, -1}, {1, 1}, {1, -1}, {-1, 1}});
    ADD_FAILURE() << "no Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a simple polygon"), std::string::npos) << e.what();
  }
}

TEST(RoomMesh, ObjFileHasTheHeaderAndEveryFace) {
  const std::string dir = (fs::temp_directory_path() / ("pagc_room_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  const AnalyticRoom box = box_room();
  const size_t faces = output::write_room_mesh_obj(dir + "/r.obj", dir + "/r.mtl", "r.texture.png", box.plan,
                                                   box.h_c, box.h_u);
  std::ifstream in(dir + "/r.obj");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_NE(first.find("normals point into the room"), std::string::npos) << first;
  EXPECT_NE(second.find("y DOWN"), std::string::npos) << second;
  size_t f = 0;
  for (std::string line; std::getline(in, line);) f += line.rfind("f ", 0) == 0;
  EXPECT_EQ(f, faces);
  fs::remove_all(dir);
}
