#include "engine/device_peaks_cache.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/log.h"
#include "engine/context.h"
#include "engine/pipeline_cache_file.h"

namespace pagc {

std::string device_peaks_key(const DeviceCaps& caps) {
  char head[96];
  std::snprintf(head, sizeof head, "%04x:%04x:%08x:", caps.vendor_id, caps.device_id, caps.driver_version);
  std::string key = head;
  for (uint8_t b : caps.pipeline_cache_uuid) {
    char h[3];
    std::snprintf(h, sizeof h, "%02x", b);
    key += h;
  }
  char build[32];
  std::snprintf(build, sizeof build, ":%016llx", static_cast<unsigned long long>(shader_build_hash()));
  key += build;
  key += ":limits=" + (caps.limits_profile.empty() ? std::string("none") : caps.limits_profile);
  const char* threads = std::getenv("LP_NUM_THREADS");  // lavapipe's rasterizer threads: the CPU it may use
  key += std::string(":LP_NUM_THREADS=") + (threads ? threads : "");
  return key;
}

DevicePeaks load_or_measure_device_peaks(Context& ctx, bool remeasure) {
  const DeviceCaps& caps = ctx.caps();
  const std::string key = device_peaks_key(caps);
  std::string path;
  if (!ctx.pipeline_cache_path().empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "device_peaks_%04x_%04x.json", caps.vendor_id, caps.device_id);
    path = (std::filesystem::path(ctx.pipeline_cache_path()).parent_path() / name).string();
  }
  if (!path.empty() && !remeasure) {
    std::ifstream f(path);
    if (f) {
      try {
        DevicePeaks p = device_peaks_from_json(nlohmann::json::parse(f));
        if (p.key == key) {
          p.from_cache = true;
          return p;
        }
      } catch (const std::exception& e) {
        log_warning("ignoring device peaks " + path + ": " + e.what() + "; measuring again");
      }
    }
  }
  DevicePeaks p = measure_device_peaks(ctx);
  p.key = key;
  if (!path.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    try {
      write_file_atomic(path, device_peaks_to_json(p).dump(1) + "\n");
    } catch (const Error& e) {
      log_warning(std::string("could not save device peaks: ") + e.what());
    }
  }
  return p;
}

}  // namespace pagc
