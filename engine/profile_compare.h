#pragma once
// Two profiles side by side (`pagc profile --compare A.json B.json`): per op or stage the time
// ratio B/A, with the noise of the runs next to it so a change smaller than the spread is not
// read as a win, and the change in each one's fraction of its device's bound (engine/roofline.h).
#include <string>
#include <vector>

#include "engine/profile_document.h"

namespace pagc {

struct CompareRow {
  std::string name;
  bool in_a = false, in_b = false;
  double a_ms = 0, b_ms = 0;  // median over the runs of the group's summed time
  double ratio = 0;           // b_ms / a_ms (0 when the group is missing on one side)
  // Relative noise: half the range of the per-run totals over their median, for A and B combined
  // as sqrt(a² + b²); 0 with one run each (then nothing can be said about noise).
  double noise = 0;
  double a_fraction = -1, b_fraction = -1;  // of the roofline bound; -1 without peaks
  // "faster", "slower", "within noise", "only in A", "only in B"
  std::string verdict;
};

// Sorted by |b_ms - a_ms|, largest first (then by time).
std::vector<CompareRow> compare_profiles(const ProfileDocument& a, const ProfileDocument& b, GroupBy by);
std::string compare_table_markdown(const std::string& title, const std::vector<CompareRow>& rows, size_t top);

}  // namespace pagc
