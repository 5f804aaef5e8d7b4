#pragma once
// The per-image summary of `pagc infer` as JSON, written from the inference's Result
// (panorama/result.h) and a plain struct with the rest (image, model, device, options, files).
// Every optional field that is unset is left out of the file, one that is set but not finite is
// written as null (computed but undefined, e.g. no valid column for h_geo).
//
// {
//   "format": "pagc-summary/1",
//   "image":  {"path", "width", "height"},            original image
//   "input":  {"width", "height"},                    the network's grid
//   "output": {"size", "width", "height", "depth", "maps"}   the per-pixel files' grid and methods
//   "valid_band": {"vfov_deg", "band_vfov_deg", "rows", ...}  --vfov: where the image lies
//   "model":  {"path", "name", "variant"},
//   "device": "...",
//   "precision": "fp32" | "fp16",                     the device storage of weights and activations
//   "camera_height_m":    {"value", "pose", "geometry", "source", "valid_columns"},
//   "ceiling_distance_m": {"value", "pose", "geometry", "kappa", "source"},
//   "metric_scale": {"factor", "camera_height_given_m", "camera_height_estimated_m", "note"},
//   "layout": {"mode", "valid", "corners", "note"},
//   "room": {"axes", "camera_height_m", "ceiling_distance_m", "ceiling_height_m", "floor_area_m2",
//            "perimeter_m", "wall_lengths_m": [...], "floor_corners_m": [[x, y, z], ...],
//            "ceiling_corners_m": [...]}      from the decoded polygon (room_measurements.h),
//            after metric_scale; "axes" states the frame (x right, y down, z forward)
//   "timings_ms": {"<stage>": ms, ..., "total": ms},   in the order given
//   "outputs": {"<kind>": "<path>", ...},              in the order given
//   "warnings": ["...", ...],
//   "extra": {..., "used_polygon"}                     anything given, then the Result's used_polygon
// }
// Empty strings, empty lists and empty groups are left out too.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "panorama/geometry/room_measurements.h"
#include "panorama/result.h"

namespace pagc::output {

struct InferenceSummary {
  std::string image_path;
  std::optional<int> image_width, image_height;  // as read
  std::optional<int> input_width, input_height;  // as fed to the network
  nlohmann::json output;      // null: left out (see above)
  nlohmann::json valid_band;  // null: left out

  std::string model_path, model_name, model_variant;
  std::string device;  // e.g. the device banner
  std::string precision;

  // The camera height and ceiling distance groups (docs/spec/GEOMETRY.md §3.1, §3.2) are the
  // result's own (its sources, |V|, κ). With a known camera height M (--camera-height) every
  // metric output file and the "room" group are rescaled by factor = M / h_c; the result was
  // rescaled too, so the network's estimates before it are given here, and they are what the two
  // groups report (unset: the result's own). Without one the factor is 1 (the network's scale).
  std::optional<HeightEstimates> network_heights;
  std::optional<double> scale_factor;
  std::optional<double> scale_camera_height_given_m;  // M (camera_height_estimated_m: the h_c it replaced)

  std::string layout_mode;            // "raw", "manhattan", ...
  std::string layout_shape;           // the decoding's polygon: "general" or "cuboid"
  std::optional<double> layout_corner_threshold;  // the decoding's corner-peak threshold
  std::string layout_corner_threshold_source;     // "option" or "default"
  std::optional<double> layout_corner_window;     // the corner peaks' window, a fraction of the width
  std::string layout_yaw;                         // "estimate" (the room's own axes) or "none"
  std::optional<geometry::RoomMeasurements> room;  // left out without a valid polygon
  // Fusion (docs/spec/GEOMETRY.md §5.1): the weight's cap w_max and where it came from ("option", "model":
  // the file's pagc.calibration, or "default"); left out without fusion.
  std::optional<double> fusion_weight_max;
  std::string fusion_weight_max_source;

  std::vector<std::pair<std::string, double>> timings_ms;  // stage → milliseconds
  std::optional<double> total_ms;
  std::vector<std::pair<std::string, std::string>> outputs;  // kind → path written
  std::vector<std::string> warnings;
  nlohmann::json extra;  // null: left out
};

// The frame sentence written as "room"."axes".
extern const char* const kRoomAxes;

// `result`: the inference the summary describes, read directly: the heights and their sources,
// |V|, κ, the decoded layout's validity, corners and note, used_polygon ("extra"). Null: those
// groups are left out.
nlohmann::ordered_json make_summary_json(const InferenceSummary& s, const Result* result);
// Atomic (atomic_file.h), indented by 2.
void write_summary_json(const std::string& path, const InferenceSummary& s, const Result* result);

}  // namespace pagc::output
