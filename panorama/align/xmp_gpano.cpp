#include "panorama/align/xmp_gpano.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace pagc::align {

namespace {

const char kJpegXmpHeader[] = "http://ns.adobe.com/xap/1.0/";  // followed by one NUL
const char kPngXmpKeyword[] = "XML:com.adobe.xmp";

bool starts_with(const std::vector<uint8_t>& b, size_t at, const void* s, size_t n) {
  return at + n <= b.size() && std::memcmp(b.data() + at, s, n) == 0;
}

uint32_t be32(const std::vector<uint8_t>& b, size_t at) {
  return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) | b[at + 3];
}

std::optional<std::string> jpeg_packet(const std::vector<uint8_t>& b, std::vector<std::string>* warnings) {
  size_t at = 2;  // after SOI
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;  // not a marker: the header segments are over
    const uint8_t marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // start of scan / end of image
    const size_t len = (size_t{b[at + 2]} << 8) | b[at + 3];
    if (len < 2 || at + 2 + len > b.size()) {
      warnings->push_back("JPEG segment at byte " + std::to_string(at) + " runs past the end of the file; XMP not read");
      return std::nullopt;
    }
    const size_t body = at + 4, body_len = len - 2;
    const size_t hdr = sizeof kJpegXmpHeader;  // with its NUL
    if (marker == 0xE1 && body_len >= hdr && starts_with(b, body, kJpegXmpHeader, hdr))
      return std::string(reinterpret_cast<const char*>(b.data() + body + hdr), body_len - hdr);
    at += 2 + len;
  }
  return std::nullopt;
}

std::optional<std::string> png_packet(const std::vector<uint8_t>& b, std::vector<std::string>* warnings) {
  size_t at = 8;  // after the signature
  while (at + 12 <= b.size()) {
    const size_t len = be32(b, at);
    if (len > b.size() || at + 12 + len > b.size()) {
      warnings->push_back("PNG chunk at byte " + std::to_string(at) + " runs past the end of the file; XMP not read");
      return std::nullopt;
    }
    const size_t data = at + 8;
    if (starts_with(b, at + 4, "IEND", 4)) return std::nullopt;
    const size_t kw = sizeof kPngXmpKeyword;  // keyword + NUL
    if (starts_with(b, at + 4, "iTXt", 4) && len >= kw + 2 && starts_with(b, data, kPngXmpKeyword, kw)) {
      // keyword\0 compression-flag compression-method language\0 translated-keyword\0 text
      const uint8_t compressed = b[data + kw];
      if (compressed) {
        warnings->push_back("PNG XMP chunk is compressed; not read");
        return std::nullopt;
      }
      size_t p = data + kw + 2;
      const size_t end = data + len;
      for (int field = 0; field < 2; ++field) {
        while (p < end && b[p] != 0) ++p;
        if (p >= end) {
          warnings->push_back("PNG XMP chunk is malformed (missing language/keyword terminator); ignored");
          return std::nullopt;
        }
        ++p;
      }
      return std::string(reinterpret_cast<const char*>(b.data() + p), end - p);
    }
    at += 12 + len;
  }
  return std::nullopt;
}

// The value of GPano:<name> as an attribute or an element, or nullopt.
std::optional<std::string> gpano_value(const std::string& x, const std::string& name) {
  const std::string key = "GPano:" + name;
  for (size_t at = x.find(key); at != std::string::npos; at = x.find(key, at + 1)) {
    size_t p = at + key.size();
    const bool element = at > 0 && x[at - 1] == '<';
    if (element) {
      if (p >= x.size() || x[p] != '>') continue;
      const size_t end = x.find('<', p + 1);
      if (end == std::string::npos) return std::string();
      return x.substr(p + 1, end - p - 1);
    }
    while (p < x.size() && std::isspace(static_cast<unsigned char>(x[p]))) ++p;
    if (p >= x.size() || x[p] != '=') continue;
    ++p;
    while (p < x.size() && std::isspace(static_cast<unsigned char>(x[p]))) ++p;
    if (p >= x.size() || (x[p] != '"' && x[p] != '\'')) return std::string();
    const size_t end = x.find(x[p], p + 1);
    if (end == std::string::npos) return std::string();
    return x.substr(p + 1, end - p - 1);
  }
  return std::nullopt;
}

std::optional<double> number_in(const std::string& x, const char* name, double lo, double hi, bool lo_open,
                                std::vector<std::string>* warnings) {
  const auto text = gpano_value(x, name);
  if (!text) return std::nullopt;
  std::string t = *text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  size_t s = 0;
  while (s < t.size() && std::isspace(static_cast<unsigned char>(t[s]))) ++s;
  t = t.substr(s);
  char* end = nullptr;
  errno = 0;
  const double v = t.empty() ? NAN : std::strtod(t.c_str(), &end);
  if (t.empty() || errno || end != t.c_str() + t.size() || !std::isfinite(v)) {
    warnings->push_back(std::string("XMP GPano:") + name + " '" + t.substr(0, 40) + "' is not a number; ignored");
    return std::nullopt;
  }
  if (v > hi || v < lo || (lo_open && v == lo)) {
    warnings->push_back(std::string("XMP GPano:") + name + " " + t + " is out of range; ignored");
    return std::nullopt;
  }
  return v;
}

}  // namespace

GPanoPose parse_gpano_xmp(const std::string& packet) {
  GPanoPose pose;
  pose.found_xmp = true;
  if (packet.find("<x:xmpmeta") == std::string::npos || packet.find("</x:xmpmeta>") == std::string::npos) {
    pose.warnings.push_back("XMP packet is truncated or malformed (no complete x:xmpmeta); ignored");
    return pose;
  }
  pose.pitch_deg = number_in(packet, "PosePitchDegrees", -90, 90, false, &pose.warnings);
  pose.roll_deg = number_in(packet, "PoseRollDegrees", -180, 180, true, &pose.warnings);
  pose.heading_deg = number_in(packet, "PoseHeadingDegrees", 0, 360, false, &pose.warnings);
  if (pose.heading_deg && *pose.heading_deg == 360) pose.heading_deg = 0.0;
  return pose;
}

std::optional<std::string> find_xmp_packet(const std::vector<uint8_t>& b, std::vector<std::string>* warnings) {
  static const uint8_t png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 2 && b[0] == 0xFF && b[1] == 0xD8) return jpeg_packet(b, warnings);
  if (starts_with(b, 0, png_sig, 8)) return png_packet(b, warnings);
  return std::nullopt;
}

GPanoPose read_gpano_pose(const std::vector<uint8_t>& file_bytes) {
  std::vector<std::string> warnings;
  const auto packet = find_xmp_packet(file_bytes, &warnings);
  GPanoPose pose;
  if (packet) pose = parse_gpano_xmp(*packet);
  pose.warnings.insert(pose.warnings.begin(), warnings.begin(), warnings.end());
  return pose;
}

}  // namespace pagc::align
