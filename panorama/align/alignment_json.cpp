#include "panorama/align/alignment_json.h"

namespace pagc::align {

const char* const kAlignmentConvention =
    "d_upright = R d_photo, R = Rx(pitch) Rz(roll) in the camera axes x right, y down, z forward; pitch: "
    "elevation of the photo's centre above the horizon; roll > 0: the horizon turns counter-clockwise in the "
    "photo (Google Photo Sphere XMP GPano)";

nlohmann::ordered_json alignment_json(const Alignment& a) {
  nlohmann::ordered_json j;
  j["source"] = a.source;
  j["pitch_deg"] = a.pitch_deg;
  j["roll_deg"] = a.roll_deg;
  nlohmann::ordered_json rot = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) rot.push_back({a.rotation(i, 0), a.rotation(i, 1), a.rotation(i, 2)});
  j["rotation_photo_to_upright"] = rot;
  if (a.source != "xmp") {
    j["segments"] = a.segments;
    j["segments_detected"] = a.segments_detected;
    j["residual_deg"] = a.residual_deg;
  }
  if (!a.note.empty()) j["note"] = a.note;
  j["convention"] = kAlignmentConvention;
  return j;
}

}  // namespace pagc::align
