#include "engine/limits_profile.h"

#include <algorithm>
#include <cstdlib>

#include "base/error.h"

namespace pagc {
namespace {

template <class T, class U>
void clamp_down(T& v, U limit) {
  v = std::min<T>(v, static_cast<T>(limit));
}
template <class T, class U>
void clamp_up(T& v, U limit) {
  v = std::max<T>(v, static_cast<T>(limit));
}

void vulkan_min(DeviceCaps& c) {
  clamp_down(c.max_texel_buffer_elements, 65536);
  clamp_down(c.max_storage_buffer_range, uint64_t(1) << 27);
  clamp_down(c.max_compute_shared_memory, 16384);
  clamp_down(c.max_workgroup_invocations, 128);
  const uint32_t size[3] = {128, 128, 64};
  for (int i = 0; i < 3; ++i) {
    clamp_down(c.max_workgroup_size[i], size[i]);
    clamp_down(c.max_workgroup_count[i], 65535);
  }
  clamp_down(c.max_push_constants_size, 128);
  clamp_up(c.min_storage_buffer_offset_alignment, 256);
  clamp_up(c.min_texel_buffer_offset_alignment, 256);
  c.subgroup_arithmetic = c.subgroup_shuffle = false;
  c.fp16_arithmetic = c.int8_arithmetic = false;
  c.storage_16bit = c.storage_8bit = false;
  c.push_descriptors = false;
}

}  // namespace

std::vector<std::string> limits_profile_names() { return {"vulkan-min"}; }

void apply_limits_profile(DeviceCaps& caps, const std::string& name) {
  if (name.empty() || name == "none") return;
  if (name == "vulkan-min") {
    vulkan_min(caps);
  } else {
    std::string known;
    for (const auto& n : limits_profile_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error(ErrorKind::InvalidArgument,
                "unknown device limits profile '" + name + "' (PAGC_DEVICE_LIMITS): expected none or " + known);
  }
  caps.limits_profile = name;
}

std::string requested_limits_profile(const std::string& requested) {
  if (!requested.empty()) return requested;
  const char* e = std::getenv("PAGC_DEVICE_LIMITS");
  return e ? e : "";
}

}  // namespace pagc
