#pragma once
// The room of a floor-plan polygon as a closed triangle mesh textured by the panorama: floor
// (y = +h_c), ceiling (y = −h_u) and one wall per polygon edge, in the camera frame of
// docs/spec/GEOMETRY.md §1.2 (metres; x right, y DOWN, z forward).
//
// - Floor and ceiling: the polygon ear-clipped (any simple polygon, L-shaped rooms included),
//   with the point below / above the camera inserted as a vertex when it lies inside a
//   triangle, so the nadir and zenith are vertices rather than smeared across a face.
// - Subdivision: each floor/ceiling triangle is cut into n² and each wall into n × m equal
//   pieces, n and m the smallest counts that keep every original edge's pieces under
//   max_angle_deg as seen from the camera (at most 96 each, for a camera close to a wall). n and m are shared by all surfaces, so the pieces of
//   neighbouring surfaces meet at the same vertices (the mesh is closed: every edge is shared by
//   exactly two faces). Fine pieces are what makes the linear texture interpolation of a
//   viewer close to the true equirectangular mapping.
// - Texture coordinates: each vertex projected back to the sphere, u = (θ + π)/(2π),
//   v = ½ − φ/π (v up). Faces across the panorama's seam (the half-plane x = 0, z < 0) are cut
//   along it, and the cut's vertices get u = 0 on the θ < 0 side and u = 1 on the other. A pole
//   vertex (on the y axis) takes, per face, the mean u of that face's other corners.
// - Winding: normals point INTO the room (counter-clockwise seen from inside), so a viewer at
//   the camera sees front faces.
#include "panorama/geometry/room_polygon.h"
#include "panorama/geometry/triangle_mesh.h"

namespace pagc::geometry {

struct RoomMeshOptions {
  double max_angle_deg = 3.0;  // > 0
};

// plan: metric floor plan (≥ 3 vertices, simple, either orientation), camera inside or not.
// Throws Error(InvalidArgument) on a bad polygon (too few or non-finite vertices, ear clipping
// fails: self-intersecting) or h_c, h_u not finite and > 0.
TriangleMesh build_room_mesh(const FloorPlan& plan, double h_c, double h_u, const RoomMeshOptions& options = {});

// Ear clipping of a simple polygon: triangles as vertex-index triples (polygon_intersection.h's
// triangulate_polygon returns positions and drops collinear vertices; the mesh needs every
// vertex by index so walls and floor share them), counter-clockwise in
// (X, Y) = (x_c, z_c) whatever the input orientation. Throws Error(InvalidArgument) when no ear
// is found (a self-intersecting or degenerate polygon).
std::vector<std::array<int, 3>> triangulate_polygon_indices(const FloorPlan& plan);

}  // namespace pagc::geometry
