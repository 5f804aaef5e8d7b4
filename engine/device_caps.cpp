#include "engine/device_caps.h"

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

std::string DeviceCaps::banner() const {
  std::ostringstream s;
  s << name << " [" << type_name() << "] driver " << (driver_name.empty() ? "?" : driver_name);
  if (!driver_info.empty()) s << " " << driver_info;
  s << " | Vulkan " << VK_API_VERSION_MAJOR(api_version) << "." << VK_API_VERSION_MINOR(api_version)
    << "." << VK_API_VERSION_PATCH(api_version);
  s << " | maxStorageBufferRange " << (max_storage_buffer_range >> 20) << " MiB";
  s << " | shared " << (max_compute_shared_memory >> 10) << " KiB";
  s << " | subgroup " << subgroup_size << (subgroup_arithmetic ? " (arith)" : "");
  s << " | fp16 " << (fp16_arithmetic ? "yes" : "no") << " int8 " << (int8_arithmetic ? "yes" : "no")
    << " 16bit-storage " << (storage_16bit ? "yes" : "no");
  s << " | push-descriptors " << (push_descriptors ? "yes" : "no");
  s << " | timestamps " << (timestamps ? "yes" : "no");
  s << " | " << (unified_memory ? "unified memory" : "discrete memory") << " "
    << (device_local_bytes >> 20) << " MiB";
  return s.str();
}

}  // namespace pagc
