#include "panorama/output/layout_columns.h"

#include "base/error.h"

namespace pagc::output {

void require_layout_columns(const LayoutColumns& c, const std::string& what, const std::string& path) {
  const std::string label = path.empty() ? what : what + " '" + path + "'";
  if (c.height <= 0)
    throw Error(ErrorKind::InvalidArgument, label + ": layout height " + std::to_string(c.height) + " must be > 0");
  if (c.phi_ceil.empty())
    throw Error(ErrorKind::InvalidArgument, label + ": no layout columns (phi_ceil is empty)");
  if (c.phi_floor.size() != c.phi_ceil.size())
    throw Error(ErrorKind::InvalidArgument, label + ": phi_floor has " + std::to_string(c.phi_floor.size()) +
                                                " columns, phi_ceil " + std::to_string(c.phi_ceil.size()));
  if (!c.corner_logit.empty() && c.corner_logit.size() != c.phi_ceil.size())
    throw Error(ErrorKind::InvalidArgument, label + ": corner_logit has " +
                                                std::to_string(c.corner_logit.size()) + " columns, phi_ceil " +
                                                std::to_string(c.phi_ceil.size()));
}

}  // namespace pagc::output
