// libFuzzer target: the room-layout readers on any text: HorizonNet label_cor text
// (parse_cor_txt), HorizonNet inference JSON (from_uv_json), MatterportLayout and ZInD JSON
// (panorama/geometry/dataset_layouts.h). Each either returns a layout or throws pagc::Error; a
// corner layout that parses then goes through what eval does with it (per-column boundaries, the
// floor plan) and survives the uv JSON round trip with the same corner count.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "base/error.h"
#include "panorama/geometry/dataset_layouts.h"
#include "panorama/geometry/layout_corners.h"

namespace g = pagc::geometry;

namespace {

void use_corners(const g::CornerLayout& l) {
  try {
    const g::CornerBoundaries b = g::boundaries_from_corners(l);
    if (b.phi_ceil.size() != static_cast<size_t>(l.width) || b.phi_floor.size() != b.phi_ceil.size())
      __builtin_trap();
  } catch (const pagc::Error&) {
  }
  (void)g::floor_plan_from_corners(l, 1.6);
  const g::CornerLayout back = g::from_uv_json(g::to_uv_json(l, 50.0, -80.0), l.width, l.height);
  if (back.corners.size() != l.corners.size()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A small panorama keeps the per-column work per input short.
  constexpr int W = 64, H = 32;
  try {
    use_corners(g::parse_cor_txt(text, W, H, "fuzz"));
  } catch (const pagc::Error&) {
  }
  try {
    use_corners(g::from_uv_json(nlohmann::json::parse(text), W, H));
  } catch (const nlohmann::json::exception&) {  // not JSON: the caller's parse step
  } catch (const pagc::Error&) {
  }
  try {
    (void)g::parse_matterport_layout(text, "fuzz");
  } catch (const pagc::Error&) {
  }
  try {
    (void)g::parse_zind_layout(text, "fuzz", "pano_1");
  } catch (const pagc::Error&) {
  }
  return 0;
}
