// libFuzzer target: the XMP GPano pose reader (panorama/align/xmp_gpano.h) on any bytes, as a
// whole file (JPEG APP1 / PNG iTXt search) and as a bare packet. It promises never to throw, and
// every value it returns to lie in its documented range; anything else is a crash here.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/align/xmp_gpano.h"

namespace {

void check(const pagc::align::GPanoPose& p) {
  if (p.pitch_deg && !(std::isfinite(*p.pitch_deg) && *p.pitch_deg >= -90.0 && *p.pitch_deg <= 90.0))
    __builtin_trap();
  if (p.roll_deg && !(std::isfinite(*p.roll_deg) && *p.roll_deg > -180.0 && *p.roll_deg <= 180.0))
    __builtin_trap();
  if (p.heading_deg && !(std::isfinite(*p.heading_deg) && *p.heading_deg >= 0.0 && *p.heading_deg < 360.0))
    __builtin_trap();
  if (p.has_pose() && !p.found_xmp) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  check(pagc::align::read_gpano_pose(bytes));
  const std::string text(reinterpret_cast<const char*>(data), size);
  pagc::align::GPanoPose packet = pagc::align::parse_gpano_xmp(text);
  packet.found_xmp = true;  // a bare packet is XMP by construction
  check(packet);
  return 0;
}
