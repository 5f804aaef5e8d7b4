#pragma once
// The camera pose a Photo Sphere file records in its XMP packet (Google's GPano namespace,
// https://developers.google.com/streetview/spherical-metadata): PosePitchDegrees,
// PoseRollDegrees, PoseHeadingDegrees, written as attributes (GPano:PosePitchDegrees="3.5") or as
// elements (<GPano:PosePitchDegrees>3.5</GPano:PosePitchDegrees>). Sign convention: that of
// gravity_rotation.h, which is Google's (pitch +up at the image centre, roll + turns the horizon
// counter-clockwise in the image, heading degrees clockwise from north).
//
// Where the packet is: JPEG APP1 segments headed "http://ns.adobe.com/xap/1.0/\0" (the standard
// packet; the extended-XMP segments are not read), PNG iTXt chunks with keyword
// "XML:com.adobe.xmp" (uncompressed; a compressed one is skipped with a warning). Anything odd
// (a truncated segment, a packet without its closing tag, a value that is not a number or is out
// of range) drops that value with a warning; it never throws.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pagc::align {

struct GPanoPose {
  bool found_xmp = false;                  // an XMP packet was present
  std::optional<double> pitch_deg;         // [-90, 90]
  std::optional<double> roll_deg;          // (-180, 180]
  std::optional<double> heading_deg;       // [0, 360)
  std::vector<std::string> warnings;       // one line each
  bool has_pose() const { return pitch_deg.has_value() || roll_deg.has_value(); }
};

// From the packet text alone.
GPanoPose parse_gpano_xmp(const std::string& packet);
// From a whole JPEG or PNG file's bytes (other formats: found_xmp = false, no warning).
GPanoPose read_gpano_pose(const std::vector<uint8_t>& file_bytes);

// The standard XMP packet of a JPEG/PNG, if any (exposed for tests and `pagc align`).
std::optional<std::string> find_xmp_packet(const std::vector<uint8_t>& file_bytes,
                                           std::vector<std::string>* warnings);

}  // namespace pagc::align
