#pragma once
// Turns a failed VkResult into a pagc::Error with a message a person can act on.
#include <volk.h>

#include <string>

namespace pagc {

const char* vk_result_name(VkResult r);
[[noreturn]] void throw_vk_error(VkResult r, const char* what);

inline void vk_check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw_vk_error(r, what);
}

}  // namespace pagc
