#pragma once
// Every op or stage placed against the device's measured peaks (engine/device_peaks.h): its
// arithmetic intensity (declared FLOPs / declared bytes), achieved GFLOP/s and GB/s, which bound
// applies (compute or memory), the fraction of that bound reached, and the time that would be
// saved if it ran at 80 % of the bound. A table, sorted by that saving, and an SVG plot.
#include <string>
#include <vector>

#include "engine/device_peaks.h"
#include "engine/profile_report.h"

namespace pagc {

struct RooflineRow {
  std::string name;
  int dispatches = 0;
  double gpu_ms = 0;
  double flops = 0, bytes = 0;
  double intensity = 0;     // FLOP per byte; 0 for an op that declares no FLOPs
  double gflops = 0, gbps = 0;
  bool memory_bound = false;  // the bandwidth roof is the lower one at this intensity
  double bound_ms = 0;        // the time at the bound: max(FLOPs / fp32 peak, bytes / bandwidth)
  double fraction = 0;        // bound_ms / gpu_ms: 1 = at the roof
  double saving_ms = 0;       // gpu_ms - bound_ms / 0.8, at least 0
};

// The bandwidth roof is DevicePeaks::memory_gbps() (storage read or texel fetch, the better).
std::vector<RooflineRow> roofline_rows(const std::vector<ProfileGroup>& groups, const DevicePeaks& peaks);
// `| name | dispatches | GPU ms | FLOP/B | GFLOP/s | GB/s | bound | of bound | saved at 80 % ms |`,
// the `top` largest savings, then "(N more)".
std::string roofline_table_markdown(const std::string& title, const std::vector<RooflineRow>& rows, size_t top);
// A standalone SVG (opens in any browser): log-log axes, the two roofs, the ridge point marked,
// one labelled dot per row.
std::string roofline_svg(const std::string& title, const std::vector<RooflineRow>& rows, const DevicePeaks& peaks);

}  // namespace pagc
