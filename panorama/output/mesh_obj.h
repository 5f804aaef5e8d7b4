#pragma once
// A textured triangle mesh as Wavefront OBJ + MTL, the panorama as the texture (Blender,
// MeshLab, three.js). Positions "v x y z" (metres, 6 significant digits), texture coordinates
// "vt u v", faces "f v/vt v/vt v/vt" (1-based), one material "panorama" whose map_Kd is the
// texture file (a name relative to the OBJ, e.g. "<stem>.texture.png"), unlit (illum 0: the
// photo is the colour). The given comment lines head the OBJ ("# ..."), so the axis convention
// travels with the file. Both files are atomic (atomic_file.h); the OBJ names the MTL by its
// file name, so they belong in one directory.
#include <string>
#include <vector>

#include "panorama/geometry/triangle_mesh.h"

namespace pagc::output {

// Throws Error(InvalidArgument) on a face index out of range or a face without texture
// coordinates; Error(BadFile) when a file cannot be written.
void write_mesh_obj(const std::string& obj_path, const std::string& mtl_path, const std::string& texture_file,
                    const geometry::TriangleMesh& mesh, const std::vector<std::string>& comments);
// The OBJ text alone (mtl_name on its mtllib line).
std::string encode_mesh_obj(const geometry::TriangleMesh& mesh, const std::string& mtl_name,
                            const std::vector<std::string>& comments);
std::string encode_mesh_mtl(const std::string& texture_file);

}  // namespace pagc::output
