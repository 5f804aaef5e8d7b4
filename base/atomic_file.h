#pragma once
// Whole-file writes that never leave a half-written result: the bytes go to a temporary file in
// the destination's directory (".<name>.tmp-XXXXXX", so the rename cannot cross file systems),
// are flushed with fsync, and the temporary is renamed over the destination. On any failure the
// temporary is removed and Error(BadFile) names the destination and the cause (missing or
// unwritable directory, disk full, file too large, target is a directory, ...). An existing file
// at the destination is replaced only on success. New files get mode 0644.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pagc {

void write_file_atomic(const std::string& path, const void* data, std::size_t size);
void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes);
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace pagc
