#include "engine/caps_adjustment.h"

#include <cstring>
#include <vector>

namespace pagc {

std::string caps_adjustment_problems(const DeviceCaps& r, const DeviceCaps& a) {
  std::vector<std::string> out;
  const auto limit = [&](const char* name, uint64_t was, uint64_t now) {
    if (now > was) out.push_back("raised " + std::string(name) + " from " + std::to_string(was) + " to " + std::to_string(now));
  };
  // Vulkan's offset alignments are powers of two, and read_binding_alignment() relies on it.
  const auto alignment = [&](const char* name, uint64_t was, uint64_t now) {
    if (now < was)
      out.push_back("lowered " + std::string(name) + " from " + std::to_string(was) + " to " + std::to_string(now));
    else if (now == 0 || (now & (now - 1)) != 0)
      out.push_back("set " + std::string(name) + " to " + std::to_string(now) + ", not a power of two");
  };
  const auto feature = [&](const char* name, bool was, bool now) {
    if (now && !was) out.push_back("turned " + std::string(name) + " on");
  };
  const auto same = [&](const char* name, bool unchanged) {
    if (!unchanged) out.push_back("changed " + std::string(name));
  };

  limit("max_storage_buffer_range", r.max_storage_buffer_range, a.max_storage_buffer_range);
  limit("max_texel_buffer_elements", r.max_texel_buffer_elements, a.max_texel_buffer_elements);
  limit("max_memory_allocation_size", r.max_memory_allocation_size, a.max_memory_allocation_size);
  limit("max_compute_shared_memory", r.max_compute_shared_memory, a.max_compute_shared_memory);
  limit("max_workgroup_invocations", r.max_workgroup_invocations, a.max_workgroup_invocations);
  for (int i = 0; i < 3; ++i) {
    const std::string axis = "[" + std::to_string(i) + "]";
    limit(("max_workgroup_size" + axis).c_str(), r.max_workgroup_size[i], a.max_workgroup_size[i]);
    limit(("max_workgroup_count" + axis).c_str(), r.max_workgroup_count[i], a.max_workgroup_count[i]);
  }
  limit("max_push_constants_size", r.max_push_constants_size, a.max_push_constants_size);
  limit("device_local_bytes", r.device_local_bytes, a.device_local_bytes);
  alignment("min_storage_buffer_offset_alignment", r.min_storage_buffer_offset_alignment,
            a.min_storage_buffer_offset_alignment);
  alignment("min_texel_buffer_offset_alignment", r.min_texel_buffer_offset_alignment,
            a.min_texel_buffer_offset_alignment);

  feature("subgroup_arithmetic", r.subgroup_arithmetic, a.subgroup_arithmetic);
  feature("subgroup_shuffle", r.subgroup_shuffle, a.subgroup_shuffle);
  feature("fp16_arithmetic", r.fp16_arithmetic, a.fp16_arithmetic);
  feature("int8_arithmetic", r.int8_arithmetic, a.int8_arithmetic);
  feature("storage_16bit", r.storage_16bit, a.storage_16bit);
  feature("fp16_texel_buffers", r.fp16_texel_buffers, a.fp16_texel_buffers);
  feature("storage_8bit", r.storage_8bit, a.storage_8bit);
  feature("push_descriptors", r.push_descriptors, a.push_descriptors);
  feature("debug_utils", r.debug_utils, a.debug_utils);
  feature("pipeline_statistics", r.pipeline_statistics, a.pipeline_statistics);
  feature("pipeline_executable_info", r.pipeline_executable_info, a.pipeline_executable_info);
  feature("timestamps", r.timestamps, a.timestamps);
  feature("unified_memory", r.unified_memory, a.unified_memory);
  feature("compute_queue", r.compute_queue, a.compute_queue);

  same("the device name", r.name == a.name);
  same("the driver name or info", r.driver_name == a.driver_name && r.driver_info == a.driver_info);
  same("the device type", r.type == a.type);
  same("the driver, vendor or device id",
       r.driver_id == a.driver_id && r.vendor_id == a.vendor_id && r.device_id == a.device_id);
  same("the driver or API version", r.driver_version == a.driver_version && r.api_version == a.api_version);
  same("the pipeline cache UUID", std::memcmp(r.pipeline_cache_uuid, a.pipeline_cache_uuid, VK_UUID_SIZE) == 0);
  same("the timestamp period or valid bits",
       r.timestamp_period_ns == a.timestamp_period_ns && r.timestamp_valid_bits == a.timestamp_valid_bits);
  same("the subgroup size", r.subgroup_size == a.subgroup_size);
  same("the limits profile name", r.limits_profile == a.limits_profile);
  // A known loop cap may only get tighter: 0 ("none known") or a larger one would let ops run
  // loops the driver silently cuts short.
  if (r.quirks.loop_iteration_cap && (!a.quirks.loop_iteration_cap || a.quirks.loop_iteration_cap > r.quirks.loop_iteration_cap))
    out.push_back("raised quirks.loop_iteration_cap from " + std::to_string(r.quirks.loop_iteration_cap) + " to " +
                  (a.quirks.loop_iteration_cap ? std::to_string(a.quirks.loop_iteration_cap) : std::string("none")));

  std::string s;
  for (size_t i = 0; i < out.size(); ++i) s += (i ? ", " : "") + out[i];
  return s;
}

}  // namespace pagc
