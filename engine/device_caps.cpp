#include "engine/device_caps.h"

#include <algorithm>
#include <sstream>

namespace pagc {

std::string DeviceCaps::type_name() const {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::vector<std::string> DeviceCaps::unmet_requirements() const {
  // The minimums the Vulkan spec guarantees, which every shader and op here may assume; a driver
  // reporting less is broken or not a compute device.
  // Shaders size their workgroups from these limits; 128 is the spec minimum.
  constexpr uint32_t kWorkgroupInvocations = 128;
  constexpr uint32_t kSharedMemory = 16384;
  constexpr uint32_t kPushConstants = 128;
  constexpr uint64_t kStorageRange = uint64_t(1) << 27;
  std::vector<std::string> out;
  auto version = [](uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
  };
  if (api_version < VK_API_VERSION_1_1) out.push_back("Vulkan 1.1 (it has " + version(api_version) + ")");
  if (!compute_queue) out.push_back("a compute queue (it has none)");
  if (max_workgroup_invocations < kWorkgroupInvocations)
    out.push_back("maxComputeWorkGroupInvocations >= " + std::to_string(kWorkgroupInvocations) + " (it has " +
                  std::to_string(max_workgroup_invocations) + ")");
  if (max_compute_shared_memory < kSharedMemory)
    out.push_back("maxComputeSharedMemorySize >= " + std::to_string(kSharedMemory) + " (it has " +
                  std::to_string(max_compute_shared_memory) + ")");
  if (max_push_constants_size < kPushConstants)
    out.push_back("maxPushConstantsSize >= " + std::to_string(kPushConstants) + " (it has " +
                  std::to_string(max_push_constants_size) + ")");
  if (max_storage_buffer_range < kStorageRange)
    out.push_back("maxStorageBufferRange >= " + std::to_string(kStorageRange) + " (it has " +
                  std::to_string(max_storage_buffer_range) + ")");
  return out;
}

std::string DeviceQuirks::describe() const {
  std::string s;
  if (loop_iteration_cap) s = "loop_iteration_cap " + std::to_string(loop_iteration_cap);
  if (texel_view_keyed_compiles) s += std::string(s.empty() ? "" : ", ") + "texel_view_keyed_compiles";
  return s.empty() ? "none" : s;
}

uint64_t DeviceQuirks::buffer_bytes(uint64_t usable) const {
  if (!texel_view_keyed_compiles) return usable;
  return (usable & (usable - 1)) == 0 ? usable + 256 : usable;  // never a power of two
}

uint64_t DeviceQuirks::texel_view_bytes(uint64_t bytes) const {
  if (!texel_view_keyed_compiles || ((bytes >> 8) & 0xff) != 0) return bytes;
  return bytes + 256;  // sets bit 8 (bits 8-15 were zero)
}

uint64_t DeviceCaps::read_binding_alignment() const {
  return std::max<uint64_t>({16, min_texel_buffer_offset_alignment, min_storage_buffer_offset_alignment});
}

std::string DeviceCaps::banner() const {
  std::ostringstream s;
  s << name << " [" << type_name() << "] driver " << (driver_name.empty() ? "?" : driver_name);
  if (!driver_info.empty()) s << " " << driver_info;
  s << " | Vulkan " << VK_API_VERSION_MAJOR(api_version) << "." << VK_API_VERSION_MINOR(api_version)
    << "." << VK_API_VERSION_PATCH(api_version);
  s << " | maxStorageBufferRange " << (max_storage_buffer_range >> 20) << " MiB";
  s << " | shared " << (max_compute_shared_memory >> 10) << " KiB";
  s << " | subgroup " << subgroup_size;
  if (subgroup_arithmetic || subgroup_shuffle)
    s << " (" << (subgroup_arithmetic ? "arith" : "") << (subgroup_arithmetic && subgroup_shuffle ? ", " : "")
      << (subgroup_shuffle ? "shuffle" : "") << ")";
  s << " | fp16 " << (fp16_arithmetic ? "yes" : "no") << " int8 " << (int8_arithmetic ? "yes" : "no")
    << " 16bit-storage " << (storage_16bit ? "yes" : "no");
  s << " | push-descriptors " << (push_descriptors ? "yes" : "no");
  s << " | timestamps " << (timestamps ? "yes" : "no");
  s << " | " << (unified_memory ? "unified memory" : "discrete memory") << " "
    << (device_local_bytes >> 20) << " MiB";
  if (!limits_profile.empty()) s << " | limits profile " << limits_profile;
  return s.str();
}

std::string DeviceCaps::limits_report() const {
  std::ostringstream s;
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  s << "limits profile: " << (limits_profile.empty() ? "none (as the driver reports)" : limits_profile) << "\n";
  s << "maxStorageBufferRange: " << max_storage_buffer_range << "\n";
  s << "maxTexelBufferElements: " << max_texel_buffer_elements << "\n";
  s << "minStorageBufferOffsetAlignment: " << min_storage_buffer_offset_alignment << "\n";
  s << "minTexelBufferOffsetAlignment: " << min_texel_buffer_offset_alignment << "\n";
  s << "maxComputeSharedMemorySize: " << max_compute_shared_memory << "\n";
  s << "maxComputeWorkGroupInvocations: " << max_workgroup_invocations << "\n";
  s << "maxComputeWorkGroupSize: " << max_workgroup_size[0] << " " << max_workgroup_size[1] << " "
    << max_workgroup_size[2] << "\n";
  s << "maxComputeWorkGroupCount: " << max_workgroup_count[0] << " " << max_workgroup_count[1] << " "
    << max_workgroup_count[2] << "\n";
  s << "maxPushConstantsSize: " << max_push_constants_size << "\n";
  s << "subgroupSize: " << subgroup_size << " (arithmetic " << yes(subgroup_arithmetic) << ", shuffle "
    << yes(subgroup_shuffle) << ")\n";
  s << "shaderFloat16: " << yes(fp16_arithmetic) << ", shaderInt8: " << yes(int8_arithmetic) << "\n";
  s << "storageBuffer16BitAccess: " << yes(storage_16bit) << ", storageBuffer8BitAccess: " << yes(storage_8bit)
    << "\n";
  s << "push descriptors: " << yes(push_descriptors) << ", timestamps: " << yes(timestamps) << "\n";
  s << "quirks: " << quirks.describe() << "\n";
  return s.str();
}

}  // namespace pagc
