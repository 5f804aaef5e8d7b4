#include "panorama/align/panorama_alignment.h"

#include <fstream>
#include <iterator>

#include "base/error.h"
#include "panorama/align/xmp_gpano.h"

namespace pagc::align {

AlignSource parse_align_source(const std::string& name) {
  if (name == "auto") return AlignSource::Auto;
  if (name == "xmp") return AlignSource::Xmp;
  if (name == "lines") return AlignSource::Lines;
  throw Error(ErrorKind::InvalidArgument, "alignment source '" + name + "': expected auto, xmp or lines");
}

const char* align_source_name(AlignSource s) {
  switch (s) {
    case AlignSource::Auto: return "auto";
    case AlignSource::Xmp: return "xmp";
    case AlignSource::Lines: return "lines";
  }
  return "auto";
}

Alignment estimate_alignment(const RgbImage& image, const std::vector<uint8_t>& file_bytes, AlignSource source,
                             std::vector<std::string>* warnings, const VanishingOptions& lines) {
  Alignment a;
  if (source != AlignSource::Lines) {
    const GPanoPose pose = read_gpano_pose(file_bytes);
    for (const auto& w : pose.warnings) warnings->push_back(w);
    if (pose.has_pose()) {
      a.source = "xmp";
      a.pitch_deg = pose.pitch_deg.value_or(0.0);
      a.roll_deg = pose.roll_deg.value_or(0.0);
      a.rotation = rotation_from_pitch_roll(a.pitch_deg, a.roll_deg);
      a.note = "XMP GPano pose";
      return a;
    }
    if (source == AlignSource::Xmp) {
      a.note = "the file has no XMP GPano PosePitchDegrees/PoseRollDegrees";
      warnings->push_back("alignment: " + a.note + "; the panorama is used as it is");
      return a;
    }
  }
  const VerticalEstimate v = estimate_vertical(image, lines);
  a.segments = v.segments;
  a.segments_detected = v.detected;
  a.residual_deg = v.residual_deg;
  if (!v.found) {
    a.note = v.note;
    warnings->push_back("alignment: no vertical vanishing point (" + v.note + "); the panorama is used as it is");
    return a;
  }
  a.source = "vanishing-point";
  pitch_roll_from_down(v.down, &a.pitch_deg, &a.roll_deg);
  a.rotation = rotation_from_pitch_roll(a.pitch_deg, a.roll_deg);
  a.note = source == AlignSource::Auto ? "no XMP pose; estimated from line segments" : "estimated from line segments";
  return a;
}

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorKind::BadFile, "cannot read '" + path + "'");
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw Error(ErrorKind::BadFile, "error reading '" + path + "'");
  return b;
}

}  // namespace pagc::align
