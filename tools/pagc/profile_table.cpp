#include "tools/pagc/profile_table.h"

#include <algorithm>

namespace pagc::cli {

void print_profile_groups(std::FILE* out, const char* title, std::vector<ProfileGroup> groups, double total_ms,
                          size_t top) {
  std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.gpu_ms > b.gpu_ms; });
  std::fprintf(out, "\n%s\n| %-28s | dispatches | GPU ms | share | GFLOP/s | GB/s |\n|---|---|---|---|---|---|\n",
               title, "name");
  for (size_t i = 0; i < groups.size() && i < top; ++i) {
    const auto& g = groups[i];
    std::fprintf(out, "| %-28s | %d | %.2f | %.1f %% | %.1f | %.1f |\n", g.name.c_str(), g.dispatches, g.gpu_ms,
                 total_ms > 0 ? 100.0 * g.gpu_ms / total_ms : 0.0, g.gflops(), g.gbps());
  }
  if (groups.size() > top) std::fprintf(out, "| (%zu more) | | | | | |\n", groups.size() - top);
}

}  // namespace pagc::cli
