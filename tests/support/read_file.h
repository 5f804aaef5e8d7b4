#pragma once
// A whole file as a string, for tests that compare or parse what a writer or a child produced.
#include <filesystem>
#include <string>

namespace pagc::test {

// The file's bytes, unchanged (binary mode); "" when it cannot be opened, so the caller's
// assertion on the content says what is missing.
std::string read_file(const std::filesystem::path& path);

}  // namespace pagc::test
