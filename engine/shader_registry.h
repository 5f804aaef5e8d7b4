#pragma once
// SPIR-V of every shaders/*.comp, embedded at build time (cmake/EmbedShaders.cmake).
#include <cstddef>
#include <cstdint>

namespace pagc::shaders {

struct ShaderBlob {
  const char* name;  // file name without .comp
  const uint32_t* words;
  size_t word_count;
};

// nullptr when no shader has that name.
const ShaderBlob* find(const char* name);
// Null-terminated table of all embedded shaders.
const ShaderBlob* all();

}  // namespace pagc::shaders
