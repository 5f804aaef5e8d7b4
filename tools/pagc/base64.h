#pragma once
// Base64 (RFC 4648, standard alphabet, '=' padding, no line breaks): how `pagc view` puts binary
// data (images, point arrays, JavaScript modules) into its HTML page, where atob() reads it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pagc::cli {

std::string base64_encode(const void* data, std::size_t size);
inline std::string base64_encode(const std::vector<std::uint8_t>& bytes) {
  return base64_encode(bytes.data(), bytes.size());
}
inline std::string base64_encode(const std::string& bytes) { return base64_encode(bytes.data(), bytes.size()); }

}  // namespace pagc::cli
