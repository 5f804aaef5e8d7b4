#pragma once
// The on-disk pipeline cache. The file starts with a strict header (magic, format version,
// vendor, device, driver version, pipelineCacheUUID, build hash, payload size and checksum); a
// file that does not match this device and build in every field, or is truncated or garbage, is
// ignored with a warning and never handed to the driver.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/device_caps.h"

namespace pagc {

struct PipelineCacheFile {
  // Directory: $PAGC_CACHE_DIR, else $XDG_CACHE_HOME/pagc, else $HOME/.cache/pagc.
  static std::string default_directory();
  static std::string path_for(const std::string& dir, const DeviceCaps& caps);

  // Returns the driver payload, or empty (with *why set) when the file is absent or rejected.
  static std::vector<uint8_t> load(const std::string& path, const DeviceCaps& caps,
                                   uint64_t build_hash, std::string* why);
  // Writes atomically (temporary name, then rename). Returns false with *why on failure.
  static bool save(const std::string& path, const DeviceCaps& caps, uint64_t build_hash,
                   const std::vector<uint8_t>& payload, std::string* why);
};

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t h = 0xcbf29ce484222325ull);
// Hash of every embedded shader and the library version: the cache's "build hash".
uint64_t shader_build_hash();

}  // namespace pagc
