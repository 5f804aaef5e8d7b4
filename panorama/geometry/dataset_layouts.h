#pragma once
// Readers for dataset room layouts, converted to this project's camera frame (docs/spec/GEOMETRY.md §1.3).
//
// MatterportLayout JSON (PanoAnnotator): points `xyz` with y up, u = 0.5 + atan2(x, −z)/(2π);
//   (x_c, z_c) = (x, −z); polygon order from layoutWalls[].pointsIdx; the floor is cameraHeight
//   below the camera (normalised to 1.6 m in that dataset) and the ceiling layoutHeight − cameraHeight
//   above it.
// ZInD zind_data.json: per-pano layouts in local units (camera height 1), z up,
//   θ = atan2(−x, y); (x_c, z_c) = (−x, y) · scale · meters_per_coordinate; metric camera height
//   camera_height · scale · meters_per_coordinate, ceiling (ceiling_height − camera_height) · same.
#include <string>

#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {

struct DatasetLayout {
  FloorPlan plan;             // camera-centric (x_c, z_c), metres (or the dataset's normalised unit)
  double camera_height = 0;   // camera to floor
  double ceiling_distance = 0;  // camera to ceiling
};

// Both throw Error(BadFile) naming the file: not JSON, a field missing or of the wrong type, an
// index out of range, fewer than 3 vertices, or a value that is not finite. The parse_* forms
// take the file's text (`path` is only for messages).
DatasetLayout read_matterport_layout(const std::string& json_path);
DatasetLayout parse_matterport_layout(const std::string& json_text, const std::string& path);

// `pano` is the key in zind_data.json ("pano_15"); `layout` one of "layout_raw",
// "layout_visible", "layout_complete".
DatasetLayout read_zind_layout(const std::string& json_path, const std::string& pano,
                               const std::string& layout = "layout_visible");
DatasetLayout parse_zind_layout(const std::string& json_text, const std::string& path, const std::string& pano,
                                const std::string& layout = "layout_visible");

}  // namespace pagc::geometry
