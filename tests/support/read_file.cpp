#include "read_file.h"

#include <fstream>
#include <sstream>

namespace pagc::test {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace pagc::test
