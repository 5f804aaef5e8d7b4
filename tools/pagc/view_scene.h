#pragma once
// Everything the `pagc view` page shows for one result <stem> of an output directory of
// `pagc infer`, as the JSON document the page reads (format "pagc-view/1"):
//   "stem", "image": {"path", "found"}        the input panorama as summary.json names it
//   "panels": [{"id", "title", "src" | "missing"}]   panorama, depth preview, layout overlay
//   "points": {"count", "stride", "grid": [W, H], "positions" (base64 float32 x y z, camera
//             frame, metres), "colors" (base64 uint8 RGB), "color_source"}
//   "layout_decoder", "room": {"floor_plan_m", "floor_y_m", "ceiling_y_m"} | null, "room_missing"
//   "summary": numbers and names from summary.json; "notes": its warnings and the viewer's own
// Read: <stem>.summary.json and <stem>.depth.npy (required: CliError(kBadInput) naming the file),
// the panorama, <stem>.preview.png, <stem>.layout.json, <stem>.layout.png (each optional; what is
// missing is said on the page).
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace pagc::cli {

struct ViewSceneOptions {
  std::int64_t max_points = 250000;  // the depth grid is subsampled to at most this many points
  int max_image_width = 2048;        // wider images are shrunk for the page
};

struct ViewScene {
  nlohmann::ordered_json json;
  std::int64_t points = 0;
  int stride = 1;
  int room_walls = 0;        // 0: no room mesh
  std::string room_missing;  // why, when there is none
};

ViewScene make_view_scene(const std::string& dir, const std::string& stem, const ViewSceneOptions& options);

}  // namespace pagc::cli
