#pragma once
// The equirectangular depth map as a triangle mesh (the surface the camera saw).
//
// Grid: pixels (x, y) with x % stride == 0 and y % stride == 0; vertex P = D·d(θ(x), φ(y)) in the
// camera frame of docs/spec/GEOMETRY.md §1.2 (metres; x right, y DOWN, z forward), as the point cloud.
// A pixel is a vertex when D is finite and > 0 and the pole mask keeps it.
// - Each grid cell gives two triangles, split along its (x+s, y)–(x, y+s) diagonal. The seam is
//   closed: the last sampled column joins column 0 (positions shared; the texture coordinate of
//   column 0 is repeated at u > 1 for those faces, exact with repeat wrapping).
// - Poles: no pixel centre lies on a pole (§1.1), so each pole gets one vertex on the axis,
//   (0, ∓D̄, 0) with D̄ the mean depth of the outermost sampled row, fanned to that row; each fan
//   triangle has its own pole texture coordinate (u at the middle of its two columns, v = 1 or 0).
//   A masked pole (zenith_deg or nadir_deg > 0) stays open.
// - Depth jumps: a triangle is dropped when one of its edges is longer than max_edge_stretch
//   times what a surface facing the camera at the nearer end's depth would make it:
//   |P_a − P_b| > k·|d_a − d_b|·min(D_a, D_b). With k = 10 that drops jumps of more than ~10
//   angular steps of relative depth and surfaces seen at less than ~6° from grazing.
// - Winding: counter-clockwise seen from the camera (face normals point toward the camera).
// - Colour: the image's RGB at the vertex's pixel (pole: the mean of its row).
// - Texture: u = (x + ½)/W, v = 1 − (y + ½)/H on the panorama (v up, as OBJ reads it).
#include <vector>

#include "panorama/geometry/pole_mask.h"
#include "panorama/geometry/triangle_mesh.h"
#include "panorama/image_input.h"

namespace pagc::output {

struct DepthMeshOptions {
  int stride = 1;                  // ≥ 1
  double max_edge_stretch = 10.0;  // k above, > 0 (+∞ keeps every face of valid vertices)
  geometry::PoleMask mask;         // pixels near the poles left out (and those poles open)
};

// depth_m: image.height × image.width, metres. Throws Error(InvalidArgument) on size mismatches
// or a bad option.
geometry::TriangleMesh build_depth_mesh(const std::vector<float>& depth_m, const RgbImage& image,
                                        const DepthMeshOptions& options = {});

}  // namespace pagc::output
