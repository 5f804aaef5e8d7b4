#pragma once
// The layout's room (floor, ceiling, walls; geometry/room_mesh.h) as a textured OBJ + MTL, the
// panorama as the texture, with the axis convention and the winding (normals into the room) in
// the OBJ's header comments.
#include <string>

#include "panorama/geometry/room_mesh.h"

namespace pagc::output {

// plan in metres (e.g. LayoutDecodeResult::metric_plan(h_c)); texture_file relative to the OBJ.
// Throws as build_room_mesh and write_mesh_obj do. Returns the number of faces written.
size_t write_room_mesh_obj(const std::string& obj_path, const std::string& mtl_path, const std::string& texture_file,
                           const geometry::FloorPlan& plan, double h_c, double h_u,
                           const geometry::RoomMeshOptions& options = {});

}  // namespace pagc::output
