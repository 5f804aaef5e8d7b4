#include "panorama/output/corner_text.h"

#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "base/atomic_file.h"

namespace pagc::output {

std::string format_cor_txt(const geometry::CornerLayout& layout, int decimals) {
  if (layout.corners.size() < 3)
    throw Error(ErrorKind::InvalidArgument, "corner text: a layout needs >= 3 corners, got " +
                                                std::to_string(layout.corners.size()));
  if (decimals < 0 || decimals > 12)
    throw Error(ErrorKind::InvalidArgument, "corner text: decimals must be in 0..12");
  std::string out;
  char buf[96];
  for (const auto& p : geometry::to_cor_id(layout)) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw Error(ErrorKind::InvalidArgument, "corner text: a corner coordinate is not finite");
    std::snprintf(buf, sizeof buf, "%.*f %.*f\n", decimals, p.x(), decimals, p.y());
    out += buf;
  }
  return out;
}

void write_cor_txt(const std::string& path, const geometry::CornerLayout& layout, int decimals) {
  write_file_atomic(path, format_cor_txt(layout, decimals));
}

}  // namespace pagc::output
