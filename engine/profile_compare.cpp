#include "engine/profile_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "engine/roofline.h"

namespace pagc {
namespace {

struct Side {
  double ms = 0, noise = 0, fraction = -1;
};

std::map<std::string, Side> sides(const ProfileDocument& doc, GroupBy by) {
  std::map<std::string, Side> out;
  std::map<std::string, double> bound;
  if (doc.has_peaks)
    for (const auto& r : roofline_rows(group_records(doc.dispatches, by), doc.peaks)) bound[r.name] = r.bound_ms;
  for (const auto& [name, runs] : doc.group_run_ms(by)) {
    Side s;
    s.ms = median_of(runs);
    const auto [lo, hi] = std::minmax_element(runs.begin(), runs.end());
    s.noise = s.ms > 0 ? 0.5 * (*hi - *lo) / s.ms : 0;
    if (doc.has_peaks && s.ms > 0) s.fraction = bound[name] / s.ms;
    out[name] = s;
  }
  return out;
}

}  // namespace

std::vector<CompareRow> compare_profiles(const ProfileDocument& a, const ProfileDocument& b, GroupBy by) {
  const auto sa = sides(a, by), sb = sides(b, by);
  std::map<std::string, CompareRow> rows;
  for (const auto& [name, s] : sa) {
    CompareRow& r = rows[name];
    r.name = name;
    r.in_a = true;
    r.a_ms = s.ms;
    r.a_fraction = s.fraction;
  }
  for (const auto& [name, s] : sb) {
    CompareRow& r = rows[name];
    r.name = name;
    r.in_b = true;
    r.b_ms = s.ms;
    r.b_fraction = s.fraction;
  }
  std::vector<CompareRow> out;
  for (auto& [name, r] : rows) {
    if (r.in_a && r.in_b) {
      const double na = sa.at(name).noise, nb = sb.at(name).noise;
      r.noise = std::sqrt(na * na + nb * nb);
      r.ratio = r.a_ms > 0 ? r.b_ms / r.a_ms : 0;
      r.verdict = std::abs(r.ratio - 1) <= r.noise ? "within noise" : r.ratio < 1 ? "faster" : "slower";
    } else {
      r.verdict = r.in_a ? "only in A" : "only in B";
    }
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    const double dx = std::abs(x.b_ms - x.a_ms), dy = std::abs(y.b_ms - y.a_ms);
    return dx != dy ? dx > dy : std::max(x.a_ms, x.b_ms) > std::max(y.a_ms, y.b_ms);
  });
  return out;
}

std::string compare_table_markdown(const std::string& title, const std::vector<CompareRow>& rows, size_t top) {
  std::string out = "\n" + title + "\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "| %-28s | A ms | B ms | B/A | noise | verdict | A of bound | B of bound | change |\n", "name");
  out += line;
  out += "|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < rows.size() && i < top; ++i) {
    const auto& r = rows[i];
    char fa[32] = "-", fb[32] = "-", dc[32] = "-";
    if (r.a_fraction >= 0) std::snprintf(fa, sizeof fa, "%.1f %%", 100 * r.a_fraction);
    if (r.b_fraction >= 0) std::snprintf(fb, sizeof fb, "%.1f %%", 100 * r.b_fraction);
    if (r.a_fraction >= 0 && r.b_fraction >= 0)
      std::snprintf(dc, sizeof dc, "%+.1f pt", 100 * (r.b_fraction - r.a_fraction));
    if (r.in_a && r.in_b)
      std::snprintf(line, sizeof line, "| %-28s | %.2f | %.2f | %.2f | ± %.1f %% | %s | %s | %s | %s |\n", r.name.c_str(),
                    r.a_ms, r.b_ms, r.ratio, 100 * r.noise, r.verdict.c_str(), fa, fb, dc);
    else
      std::snprintf(line, sizeof line, "| %-28s | %.2f | %.2f | - | - | %s | %s | %s | - |\n", r.name.c_str(), r.a_ms,
                    r.b_ms, r.verdict.c_str(), fa, fb);
    out += line;
  }
  if (rows.size() > top) {
    std::snprintf(line, sizeof line, "| (%zu more) | | | | | | | | |\n", rows.size() - top);
    out += line;
  }
  return out;
}

}  // namespace pagc
