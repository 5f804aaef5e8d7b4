#include "network/memory_plan.h"

#include <algorithm>
#include <numeric>

namespace pagc {

MemoryPlan plan_memory(const std::vector<LiveRange>& requests, uint64_t alignment) {
  MemoryPlan plan;
  plan.offsets.assign(requests.size(), 0);
  std::vector<size_t> order(requests.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return requests[a].bytes > requests[b].bytes; });
  auto aligned = [&](uint64_t v) { return (v + alignment - 1) / alignment * alignment; };
  std::vector<size_t> placed;
  for (size_t i : order) {
    const LiveRange& r = requests[i];
    plan.naive_bytes += aligned(r.bytes);
    // Occupied intervals of tensors alive at the same time, sorted by offset.
    std::vector<std::pair<uint64_t, uint64_t>> busy;
    for (size_t j : placed) {
      const LiveRange& o = requests[j];
      if (o.first <= r.last && r.first <= o.last) busy.emplace_back(plan.offsets[j], plan.offsets[j] + aligned(o.bytes));
    }
    std::sort(busy.begin(), busy.end());
    // Best fit: the smallest gap that holds it, else the end.
    const uint64_t need = aligned(r.bytes);
    uint64_t best = UINT64_MAX, best_gap = UINT64_MAX, cursor = 0;
    for (const auto& [b, e] : busy) {
      if (b > cursor && b - cursor >= need && b - cursor < best_gap) {
        best = cursor;
        best_gap = b - cursor;
      }
      cursor = std::max(cursor, e);
    }
    if (best == UINT64_MAX) best = cursor;
    plan.offsets[i] = best;
    plan.total_bytes = std::max(plan.total_bytes, best + need);
    placed.push_back(i);
  }
  return plan;
}

}  // namespace pagc
