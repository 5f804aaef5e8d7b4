#pragma once
// The per-op / per-stage GPU-time table shared by `pagc profile` and `pagc-bench network
// --profile`, in Markdown (it pastes into docs/PERFORMANCE.md as it is).
#include <cstddef>
#include <string>
#include <vector>

#include "engine/profile_report.h"

namespace pagc {

// A title line, then the groups sorted by GPU time (the `top` largest, then a "(N more)" row);
// share is of `total_ms` (0 when total_ms ≤ 0).
std::string profile_table_markdown(const std::string& title, std::vector<ProfileGroup> groups, double total_ms,
                                   size_t top);

}  // namespace pagc
