#include "engine/vk_check.h"

#include "base/error.h"

namespace pagc {

const char* vk_result_name(VkResult r) {
  switch (r) {
#define PAGC_CASE(x) \
  case x: return #x;
    PAGC_CASE(VK_SUCCESS)
    PAGC_CASE(VK_NOT_READY)
    PAGC_CASE(VK_TIMEOUT)
    PAGC_CASE(VK_INCOMPLETE)
    PAGC_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    PAGC_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    PAGC_CASE(VK_ERROR_INITIALIZATION_FAILED)
    PAGC_CASE(VK_ERROR_DEVICE_LOST)
    PAGC_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    PAGC_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    PAGC_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    PAGC_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    PAGC_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    PAGC_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    PAGC_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    PAGC_CASE(VK_ERROR_FRAGMENTED_POOL)
    PAGC_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
#undef PAGC_CASE
    default: return "VK_ERROR_UNKNOWN";
  }
}

void throw_vk_error(VkResult r, const char* what) {
  std::string msg = std::string(what) + " failed: " + vk_result_name(r);
  switch (r) {
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      throw Error(ErrorKind::OutOfDeviceMemory,
                  msg + " (try a smaller input size or close other GPU programs)");
    case VK_ERROR_DEVICE_LOST:
      throw Error(ErrorKind::DeviceLost,
                  msg + " (the driver reset the device; a shader may have run too long)");
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      throw Error(ErrorKind::NoDevice,
                  msg + " (no Vulkan 1.1 driver: install mesa-vulkan-drivers for lavapipe)");
    case VK_ERROR_EXTENSION_NOT_PRESENT:
    case VK_ERROR_FEATURE_NOT_PRESENT:
      throw Error(ErrorKind::MissingFeature, msg);
    default:
      throw Error(ErrorKind::Vulkan, msg);
  }
}

}  // namespace pagc
