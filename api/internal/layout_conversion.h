#pragma once
// pagc::DecodedLayout (the public plain values of api/pagc.h) to and from the panorama library's
// geometry::LayoutDecodeResult, for the library code that scores, writes or rescales a layout.
// Both directions copy every field, so a round trip is exact.
#include "api/pagc.h"
#include "panorama/geometry/layout_decode.h"

namespace pagc::internal {

DecodedLayout to_public(const geometry::LayoutDecodeResult& decoded);
geometry::LayoutDecodeResult to_geometry(const DecodedLayout& decoded);
geometry::CornerLayout to_geometry(const RoomCorners& corners);
geometry::FloorPlan to_geometry(const std::vector<FloorPlanPoint>& plan);

}  // namespace pagc::internal
