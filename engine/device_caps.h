#pragma once
// What a device can do, filled once when the context is created. Ops read this; they never test
// vendor names themselves.
#include <volk.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pagc {

struct DeviceCaps {
  std::string name;
  std::string driver_name;
  std::string driver_info;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  VkDriverId driver_id = static_cast<VkDriverId>(0);
  uint32_t vendor_id = 0, device_id = 0, driver_version = 0, api_version = 0;
  uint8_t pipeline_cache_uuid[VK_UUID_SIZE] = {};

  // Limits
  uint64_t max_storage_buffer_range = 0;
  uint64_t max_texel_buffer_elements = 0;
  uint64_t min_storage_buffer_offset_alignment = 1;
  uint64_t min_texel_buffer_offset_alignment = 1;
  uint64_t max_memory_allocation_size = 0;
  uint32_t max_compute_shared_memory = 0;
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_workgroup_count[3] = {};
  uint32_t max_push_constants_size = 0;
  uint64_t device_local_bytes = 0;

  // Subgroups (never assumed by shaders; used to pick variants)
  uint32_t subgroup_size = 0;
  bool subgroup_arithmetic = false;

  // Storage / arithmetic types
  bool fp16_arithmetic = false;
  bool int8_arithmetic = false;
  bool storage_16bit = false;
  bool storage_8bit = false;

  bool push_descriptors = false;
  bool debug_utils = false;

  // Timestamps
  bool timestamps = false;
  double timestamp_period_ns = 1.0;
  uint32_t timestamp_valid_bits = 0;

  // Memory: device-local memory the host can map directly (UMA: lavapipe, Mali, Adreno, Jetson).
  bool unified_memory = false;

  bool compute_queue = false;  // some queue family supports compute

  // Known driver traits
  bool is_cpu_driver() const { return type == VK_PHYSICAL_DEVICE_TYPE_CPU; }

  // What pagc needs of every device, each unmet one as a phrase ("Vulkan 1.1 (it has 1.0.0)");
  // empty when the device is usable. Ops check their own, shape-dependent limits.
  std::vector<std::string> unmet_requirements() const;

  std::string type_name() const;
  // One line: name, type, driver, limits and features.
  std::string banner() const;
};

}  // namespace pagc
