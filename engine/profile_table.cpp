#include "engine/profile_table.h"

#include <algorithm>
#include <cstdio>

namespace pagc {

std::string profile_table_markdown(const std::string& title, std::vector<ProfileGroup> groups, double total_ms,
                                   size_t top) {
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.gpu_ms > b.gpu_ms; });
  std::string out = "\n" + title + "\n";
  char line[512];
  std::snprintf(line, sizeof line, "| %-28s | dispatches | GPU ms | share | GFLOP/s | GB/s |\n", "name");
  out += line;
  out += "|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < groups.size() && i < top; ++i) {
    const auto& g = groups[i];
    std::snprintf(line, sizeof line, "| %-28s | %d | %.2f | %.1f %% | %.1f | %.1f |\n", g.name.c_str(), g.dispatches,
                  g.gpu_ms, total_ms > 0 ? 100.0 * g.gpu_ms / total_ms : 0.0, g.gflops(), g.gbps());
    out += line;
  }
  if (groups.size() > top) {
    std::snprintf(line, sizeof line, "| (%zu more) | | | | | |\n", groups.size() - top);
    out += line;
  }
  return out;
}

}  // namespace pagc
