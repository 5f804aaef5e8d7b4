#pragma once
// The per-op / per-stage GPU-time table of `pagc profile`, in Markdown (pastes into
// docs/PERFORMANCE.md as it is); the same columns as `pagc-bench network --profile`.
#include <cstddef>
#include <cstdio>
#include <vector>

#include "engine/profile_report.h"

namespace pagc::cli {

// Groups sorted by GPU time, the `top` largest; share is of `total_ms`.
void print_profile_groups(std::FILE* out, const char* title, std::vector<ProfileGroup> groups, double total_ms,
                          size_t top);

}  // namespace pagc::cli
