#include "panorama/output/grid_check.h"

#include "base/error.h"

namespace pagc::output {

void require_grid(const std::string& what, const std::string& path, std::size_t values, int width,
                  int height) {
  const std::string label = path.empty() ? what : what + " '" + path + "'";
  if (width <= 0 || height <= 0)
    throw Error(ErrorKind::InvalidArgument, label + ": grid " + std::to_string(width) +
                                                "x" + std::to_string(height) +
                                                " (width x height) must have both sides > 0");
  const std::size_t need = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (values != need)
    throw Error(ErrorKind::InvalidArgument,
                label + ": " + std::to_string(values) + " values for a " +
                    std::to_string(width) + "x" + std::to_string(height) +
                    " (width x height) grid, expected " + std::to_string(need));
}

}  // namespace pagc::output
