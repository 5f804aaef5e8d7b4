#include "engine/pipeline_cache_file.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "engine/shader_registry.h"

namespace pagc {
namespace {

constexpr char kMagic[8] = {'P', 'A', 'G', 'C', 'P', 'C', 'A', 'C'};
constexpr uint32_t kFormatVersion = 1;

#pragma pack(push, 1)
struct Header {
  char magic[8];
  uint32_t format_version;
  uint32_t vendor_id;
  uint32_t device_id;
  uint32_t driver_version;
  uint8_t uuid[VK_UUID_SIZE];
  uint64_t build_hash;
  uint64_t payload_size;
  uint64_t payload_hash;
};
#pragma pack(pop)

Header make_header(const DeviceCaps& caps, uint64_t build_hash) {
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.format_version = kFormatVersion;
  h.vendor_id = caps.vendor_id;
  h.device_id = caps.device_id;
  h.driver_version = caps.driver_version;
  std::memcpy(h.uuid, caps.pipeline_cache_uuid, VK_UUID_SIZE);
  h.build_hash = build_hash;
  return h;
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t h) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t shader_build_hash() {
  static const uint64_t hash = [] {
    const char* version = "pagc-0.1";
    uint64_t h = fnv1a64(version, std::strlen(version));
    for (const shaders::ShaderBlob* s = shaders::all(); s->name; ++s) {
      h = fnv1a64(s->name, std::strlen(s->name), h);
      h = fnv1a64(s->words, s->word_count * 4, h);
    }
    return h;
  }();
  return hash;
}

std::string PipelineCacheFile::default_directory() {
  if (const char* d = std::getenv("PAGC_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/pagc";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/pagc";
  return "";
}

std::string PipelineCacheFile::path_for(const std::string& dir, const DeviceCaps& caps) {
  char name[96];
  std::snprintf(name, sizeof name, "/pipeline_cache_%04x_%04x.bin", caps.vendor_id, caps.device_id);
  return dir + name;
}

std::vector<uint8_t> PipelineCacheFile::load(const std::string& path, const DeviceCaps& caps,
                                             uint64_t build_hash, std::string* why) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *why = "";  // absent: not worth a warning
    return {};
  }
  f.seekg(0, std::ios::end);
  const auto file_size = static_cast<uint64_t>(f.tellg());
  f.seekg(0);
  Header h{};
  if (file_size < sizeof h || !f.read(reinterpret_cast<char*>(&h), sizeof h)) {
    *why = "truncated header";
    return {};
  }
  const Header want = make_header(caps, build_hash);
  if (std::memcmp(h.magic, kMagic, 8) != 0) {
    *why = "not a pagc pipeline cache (bad magic)";
    return {};
  }
  if (h.format_version != want.format_version) { *why = "format version differs"; return {}; }
  if (h.vendor_id != want.vendor_id || h.device_id != want.device_id) {
    *why = "made for another device";
    return {};
  }
  if (h.driver_version != want.driver_version) { *why = "made by another driver version"; return {}; }
  if (std::memcmp(h.uuid, want.uuid, VK_UUID_SIZE) != 0) { *why = "pipelineCacheUUID differs"; return {}; }
  if (h.build_hash != want.build_hash) { *why = "made by another pagc build"; return {}; }
  if (h.payload_size != file_size - sizeof h) {
    *why = "payload size " + std::to_string(file_size - sizeof h) + " bytes, header says " +
           std::to_string(h.payload_size);
    return {};
  }
  std::vector<uint8_t> payload(h.payload_size);
  if (!f.read(reinterpret_cast<char*>(payload.data()), static_cast<std::streamsize>(payload.size()))) {
    *why = "truncated payload";
    return {};
  }
  if (fnv1a64(payload.data(), payload.size()) != h.payload_hash) {
    *why = "payload checksum mismatch (corrupt file)";
    return {};
  }
  why->clear();
  return payload;
}

bool PipelineCacheFile::save(const std::string& path, const DeviceCaps& caps, uint64_t build_hash,
                             const std::vector<uint8_t>& payload, std::string* why) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  Header h = make_header(caps, build_hash);
  h.payload_size = payload.size();
  h.payload_hash = fnv1a64(payload.data(), payload.size());
  // A unique temporary beside the file, renamed over it: processes sharing the cache (tests run
  // side by side) never write into one another's half-written file.
  std::vector<uint8_t> bytes(sizeof h + payload.size());
  std::memcpy(bytes.data(), &h, sizeof h);
  if (!payload.empty()) std::memcpy(bytes.data() + sizeof h, payload.data(), payload.size());
  try {
    write_file_atomic(path, bytes);
  } catch (const Error& e) {
    *why = e.what();
    return false;
  }
  return true;
}

}  // namespace pagc
