#pragma once
// Turns per-dispatch records into a Chrome trace-event JSON (opens in Perfetto and
// chrome://tracing) and into totals grouped by op or by stage.
// The trace: every dispatch one complete ("X") event, first and in recording order, on the track
// of its network stage (the stage up to its first '.'; tracks named by "M" events); a barrier an
// instant ("i") event where it was recorded, before its dispatch; "C" counters GFLOP/s and GB/s
// per dispatch (0 between dispatches); `profile`, when given, in otherData.profile.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/dispatch_record.h"

namespace pagc {

struct ProfileGroup {
  std::string name;
  int dispatches = 0;
  double gpu_ms = 0;
  uint64_t flops = 0, bytes = 0;
  double gflops() const { return gpu_ms > 0 ? flops / (gpu_ms * 1e6) : 0; }
  double gbps() const { return gpu_ms > 0 ? bytes / (gpu_ms * 1e6) : 0; }
};

enum class GroupBy { Op, Stage, TopStage };  // TopStage: the stage name up to its first '.'

std::vector<ProfileGroup> group_records(const std::vector<DispatchRecord>& records, GroupBy by);
std::string chrome_trace_json(const std::vector<DispatchRecord>& records, const std::string& device,
                              const nlohmann::json& profile = nullptr);
// Writes atomically; throws pagc::Error (BadFile) naming the path on failure.
void write_chrome_trace(const std::string& path, const std::vector<DispatchRecord>& records,
                        const std::string& device, const nlohmann::json& profile = nullptr);

}  // namespace pagc
