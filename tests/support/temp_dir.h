#pragma once
// A fresh directory under the system temporary directory, removed with everything in it when the
// object goes out of scope (tests that write files).
#include <filesystem>
#include <string>
#include <vector>

namespace pagc::test {

class TempDir {
 public:
  // prefix names the directory (prefix + "XXXXXX", made by mkdtemp); throws when it cannot be made.
  explicit TempDir(const std::string& prefix = "pagc_test_");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  // The names of every entry directly in the directory (temporaries included), sorted: what
  // a writer left behind.
  std::vector<std::string> entries() const;

 private:
  std::filesystem::path path_;
};

}  // namespace pagc::test
