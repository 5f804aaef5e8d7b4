#pragma once
// Counts what VK_LAYER_KHRONOS_validation reports, process-wide, so a test harness can fail any
// test during which a message appeared.
#include <cstdint>
#include <string>
#include <vector>

namespace pagc::validation {

struct Counts {
  uint64_t errors = 0;
  uint64_t warnings = 0;
};

Counts counts();
// The last few messages (for a test failure to print).
std::vector<std::string> recent_messages();
void clear_recent_messages();

// Called by the debug messenger.
void record(bool is_error, const std::string& message);

// True when VK_LAYER_KHRONOS_validation is installed (needs the loader initialised).
bool layer_available();

}  // namespace pagc::validation
