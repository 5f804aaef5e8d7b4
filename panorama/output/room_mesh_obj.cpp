#include "panorama/output/room_mesh_obj.h"

#include <cstdio>

#include "panorama/output/axis_convention.h"
#include "panorama/output/mesh_obj.h"

namespace pagc::output {

size_t write_room_mesh_obj(const std::string& obj_path, const std::string& mtl_path, const std::string& texture_file,
                           const geometry::FloorPlan& plan, double h_c, double h_u,
                           const geometry::RoomMeshOptions& options) {
  const geometry::TriangleMesh mesh = geometry::build_room_mesh(plan, h_c, h_u, options);
  char line[160];
  std::snprintf(line, sizeof line,
                "pagc room mesh of the layout: %zu corners, floor at y = %.4f, ceiling at y = %.4f; closed, normals "
                "point into the room",
                plan.size(), h_c, -h_u);
  write_mesh_obj(obj_path, mtl_path, texture_file, mesh, {line, kAxisConvention});
  return mesh.faces.size();
}

}  // namespace pagc::output
