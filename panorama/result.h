#pragma once
// pagc::Result: everything one inference produced, as plain values, and the one type it travels
// in from the GPU stage to the files. The PA-BDR / FMG / fusion stage (network/room_fusion.h)
// reads its buffers back into a Result, Model::run (api/pagc.h) adds the network's own outputs
// and the timings, infer_photo (api/photo_inference.h) moves it into the photo's frame and
// units, and the writers (api/output_files.h) write every file and summary.json from it.
// Needs the standard library and two installed headers only: it is part of the public API.
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "base/dispatch_record.h"
#include "panorama/geometry/background_depth_options.h"

namespace pagc {

struct Timings {
  double preprocess_ms = 0;   // resize + normalise on the host
  double upload_ms = 0, gpu_ms = 0, download_ms = 0;  // gpu: the command buffer, submit to fence
  double geometry_ms = 0;     // manhattan: host decoding + the second submission
  double total_ms = 0;
};

// The Manhattan layout decoding of one inference (panorama/geometry/layout_decode.h describes the
// steps), as plain values; the library converts it from and to its own geometry types.
struct RoomCorner {
  double x = 0.0;        // column (pixel i's centre at i)
  double y_ceil = 0.0;   // row of the ceiling corner
  double y_floor = 0.0;  // row of the floor corner
};
struct RoomCorners {
  int width = 1024, height = 512;   // the grid the columns and rows refer to
  std::vector<RoomCorner> corners;  // HorizonNet cor_id order, min-x first
};
using FloorPlanPoint = std::array<double, 2>;  // (x_c, z_c), camera at the origin
struct LayoutHeightRatio {
  double z0 = 50.0;    // HorizonNet's ceiling plane
  double z1 = 0.0;     // floor plane, < 0
  double kappa = 0.0;  // h_u / h_c = z0 / |z1|
};
struct LayoutWall {
  int type = 0;        // 0: x_pp = value, 1: y_pp = value
  double value = 0.0;  // HorizonNet floor-plan units (ceiling at z0 = 50)
  double score = 0.0;
  int group = -1;      // column group it was voted from; −1 for an inferred wall
};
struct DecodedLayout {
  bool valid = false;   // a simple polygon that contains the camera
  bool cuboid = false;  // the cuboid path produced it (asked for or fallback)
  std::string note;     // why a fallback happened, empty otherwise
  LayoutHeightRatio ratio;
  std::vector<int> peaks;         // peak columns used, sorted
  std::vector<LayoutWall> walls;  // in the frame rotated by −yaw
  double yaw = 0.0;               // the room's yaw α, radians; 0 without decode.align_yaw
  RoomCorners corners;
  std::vector<FloorPlanPoint> plan_pp;    // corners in (x_pp, y_pp) units
  std::vector<FloorPlanPoint> plan_unit;  // (x_c, z_c) in units of the camera height h_c
};

struct LayoutResult {
  std::vector<float> corner_logit, phi_ceil, phi_floor;  // per column (W), radians
  DecodedLayout decoded;                                 // corners, polygon
};

struct Result {
  int height = 0, width = 0;
  std::vector<float> predicted_depth;   // D_p, metres
  std::vector<float> fused_depth;       // D_f = w·D_b + (1 − w)·D_p (D_p without the layout decoder)
  std::vector<float> background_depth;  // D_b (empty without the layout decoder)
  std::vector<float> background_valid;  // 0/1
  std::vector<float> fusion_weight;     // w
  std::vector<float> background_prob, irregular_prob;  // σ(z_bg), σ(z_ir); empty without the region decoder
  std::optional<LayoutResult> layout;
  // Camera height h_c and its parts (PA-BDR), ceiling distance h_u; NaN when undefined.
  double camera_height = NAN, ceiling_distance = NAN;
  std::optional<double> pose_camera_height, pose_ceiling_distance;  // ĥ_c, ĥ_u
  std::optional<double> geometric_camera_height;                   // h_geo
  std::optional<double> geometric_ceiling_distance;                 // depth-based h_u (CeilingMode::DepthBased)
  std::optional<double> kappa;                                      // h_u / h_c from the layout
  int columns_used = 0;                                             // |V|
  geometry::HeightSource height_source = geometry::HeightSource::None;
  geometry::CeilingSource ceiling_source = geometry::CeilingSource::None;
  bool used_polygon = false;  // manhattan mode with a valid polygon
  Timings timings;
  std::vector<DispatchRecord> dispatches;  // with ModelLoadOptions::profile
};

// A Result's height estimates on their own: what summary.json reports as the network's estimate
// after --camera-height has rescaled the Result itself (api/metric_scale.h).
struct HeightEstimates {
  double camera_height = NAN, ceiling_distance = NAN;
  std::optional<double> pose_camera_height, pose_ceiling_distance;
  std::optional<double> geometric_camera_height, geometric_ceiling_distance;
};
inline HeightEstimates height_estimates(const Result& r) {
  return {r.camera_height,           r.ceiling_distance,          r.pose_camera_height,
          r.pose_ceiling_distance,   r.geometric_camera_height,   r.geometric_ceiling_distance};
}

}  // namespace pagc
