#pragma once
// Size checks shared by the result writers: every grid is row-major height×width.
#include <cstddef>
#include <string>

namespace pagc::output {

// Throws Error(InvalidArgument) "<what> '<path>': ..." (no path when empty) unless width, height > 0 and
// values == width·height.
void require_grid(const std::string& what, const std::string& path, std::size_t values, int width,
                  int height);

}  // namespace pagc::output
