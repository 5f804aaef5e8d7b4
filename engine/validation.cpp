#include "engine/validation.h"

#include <volk.h>

#include <atomic>
#include <cstring>
#include <deque>
#include <mutex>

namespace pagc::validation {
namespace {
std::atomic<uint64_t> g_errors{0}, g_warnings{0};
std::mutex g_mutex;
std::deque<std::string> g_recent;
}  // namespace

Counts counts() { return {g_errors.load(), g_warnings.load()}; }

std::vector<std::string> recent_messages() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return {g_recent.begin(), g_recent.end()};
}

void clear_recent_messages() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_recent.clear();
}

void record(bool is_error, const std::string& message) {
  (is_error ? g_errors : g_warnings)++;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_recent.push_back((is_error ? "error: " : "warning: ") + message);
  while (g_recent.size() > 16) g_recent.pop_front();
}

bool layer_available() {
  if (!vkEnumerateInstanceLayerProperties) return false;
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0) return true;
  return false;
}

}  // namespace pagc::validation
