#pragma once
// Liveness-based placement of activations in one buffer: tensors whose lifetimes (the first and
// last node that touches them) overlap never share bytes; the others may.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pagc {

struct LiveRange {
  uint64_t bytes = 0;
  int first = 0, last = 0;  // inclusive node indices
};

struct MemoryPlan {
  std::vector<uint64_t> offsets;  // per request, aligned
  uint64_t total_bytes = 0;       // size of the one buffer
  uint64_t naive_bytes = 0;       // sum of all sizes (no reuse), for reports
};

// Greedy best-fit by decreasing size; deterministic.
MemoryPlan plan_memory(const std::vector<LiveRange>& requests, uint64_t alignment);

}  // namespace pagc
