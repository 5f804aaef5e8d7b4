#pragma once
// pagc::DecodedLayout (the plain values of panorama/result.h) to and from the geometry library's
// geometry::LayoutDecodeResult (Eigen floor plans, JSON helpers): the GPU stage converts its
// decoding once into the Result, and the code that scores, writes or rescales a layout converts
// back. Both directions copy every field, so a round trip is exact.
#include "panorama/geometry/layout_decode.h"
#include "panorama/result.h"

namespace pagc {

DecodedLayout to_public(const geometry::LayoutDecodeResult& decoded);
geometry::LayoutDecodeResult to_geometry(const DecodedLayout& decoded);
// The network's layout output, 3·W floats (corner logit, φ_c, φ_f, each W long), as the Result's
// three per-column channels; `decoded` is left empty.
LayoutResult layout_channels(const std::vector<float>& layout_3xw, int width);
geometry::CornerLayout to_geometry(const RoomCorners& corners);
geometry::FloorPlan to_geometry(const std::vector<FloorPlanPoint>& plan);

}  // namespace pagc
