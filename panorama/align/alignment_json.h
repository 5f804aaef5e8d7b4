#pragma once
// An Alignment as JSON (`pagc align --json`, summary.json "alignment"):
//   {"source", "pitch_deg", "roll_deg", "rotation_photo_to_upright": [[3], [3], [3]],
//    "segments", "segments_detected", "residual_deg", "note", "convention"}
// segments/residual only for source "vanishing-point"; "convention" is one line of
// gravity_rotation.h's sign convention.
#include <nlohmann/json.hpp>

#include "panorama/align/gravity_rotation.h"

namespace pagc::align {

extern const char* const kAlignmentConvention;

nlohmann::ordered_json alignment_json(const Alignment& a);

}  // namespace pagc::align
