#pragma once
// The options of the Manhattan layout decoding (layout_decode.h describes the steps they tune).
// Standard library only: the public API (api/pagc.h, ModelLoadOptions::decode) uses this type.
namespace pagc::geometry {

enum class LayoutDecodeMode { General, Cuboid };

struct LayoutDecodeOptions {
  LayoutDecodeMode mode = LayoutDecodeMode::General;
  double peak_window_fraction = 0.05;  // r = round(fraction · W/2) columns
  double min_peak_general = 0.05;      // the RGCNet tester passes 0
  double wall_tolerance = 0.1;         // tol = wall_tolerance·|z1| (= 0.16 m at a 1.6 m camera)
  bool vote_count_quirk = true;        // HorizonNet compares the group *count* with tol: keep
  bool fallback_to_cuboid = true;      // general polygon invalid → cuboid from the top-4 peaks
  // Vote in the room's own axes (step 4), the default since photos are rarely turned to their
  // walls: on the real-photo validation set the default model's ZInD 3D IoU is 0.614 with it and
  // 0.569 without; on 300 held-out pagc-synth rooms 0.6938 against 0.6945 (docs/RESULTS.md).
  // false: HorizonNet's axis-aligned voting.
  bool align_yaw = true;
};

}  // namespace pagc::geometry
