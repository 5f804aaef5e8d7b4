#include "engine/profile_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "base/atomic_file.h"
#include "base/error.h"

namespace pagc {

std::vector<ProfileGroup> group_records(const std::vector<DispatchRecord>& records, GroupBy by) {
  std::map<std::string, ProfileGroup> groups;
  for (const auto& r : records) {
    std::string key = by == GroupBy::Op ? r.op : r.stage;
    if (by == GroupBy::TopStage) key = key.substr(0, key.find('.'));
    if (key.empty()) key = "(none)";
    ProfileGroup& g = groups[key];
    g.name = key;
    g.dispatches++;
    g.gpu_ms += std::max(0.0, r.gpu_ms);
    g.flops += r.flops;
    g.bytes += r.bytes;
  }
  std::vector<ProfileGroup> out;
  for (auto& [k, g] : groups) out.push_back(g);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.gpu_ms > b.gpu_ms; });
  return out;
}

std::string chrome_trace_json(const std::vector<DispatchRecord>& records, const std::string& device,
                              const nlohmann::json& profile) {
  nlohmann::json events = nlohmann::json::array(), extra = nlohmann::json::array();
  std::map<std::string, int> track;  // top stage -> tid, in order of first appearance
  for (const auto& r : records) {
    const std::string top = r.stage.empty() ? "(none)" : r.stage.substr(0, r.stage.find('.'));
    if (!track.count(top)) {
      const int tid = static_cast<int>(track.size()) + 1;
      track[top] = tid;
      extra.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", tid}, {"args", {{"name", top}}}});
      extra.push_back({{"name", "thread_sort_index"}, {"ph", "M"}, {"pid", 1}, {"tid", tid}, {"args", {{"sort_index", tid}}}});
    }
  }
  for (size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const int tid = track[r.stage.empty() ? "(none)" : r.stage.substr(0, r.stage.find('.'))];
    const double ts = std::max(0.0, r.start_ms) * 1000.0, dur = std::max(0.0, r.gpu_ms) * 1000.0;  // microseconds
    nlohmann::json e;
    e["name"] = r.op;
    e["cat"] = r.stage.empty() ? "dispatch" : r.stage;
    e["ph"] = "X";
    e["pid"] = 1;
    e["tid"] = tid;
    e["ts"] = ts;
    e["dur"] = dur;
    e["args"] = {{"index", i},
                 {"stage", r.stage},
                 {"groups", {r.groups[0], r.groups[1], r.groups[2]}},
                 {"flops", r.flops},
                 {"bytes", r.bytes},
                 {"barrier_before", r.barrier_before},
                 {"declared_invocations", r.declared_invocations}};
    if (r.invocations >= 0) e["args"]["invocations"] = r.invocations;
    events.push_back(std::move(e));
    if (r.barrier_before)
      extra.push_back({{"name", "barrier"}, {"cat", "barrier"}, {"ph", "i"}, {"s", "t"}, {"pid", 1}, {"tid", tid},
                       {"ts", ts}, {"args", {{"before", i}}}});
    const double gflops = r.gpu_ms > 0 ? r.flops / (r.gpu_ms * 1e6) : 0, gbps = r.gpu_ms > 0 ? r.bytes / (r.gpu_ms * 1e6) : 0;
    extra.push_back({{"name", "GFLOP/s"}, {"ph", "C"}, {"pid", 1}, {"ts", ts}, {"args", {{"GFLOP/s", gflops}}}});
    extra.push_back({{"name", "GB/s"}, {"ph", "C"}, {"pid", 1}, {"ts", ts}, {"args", {{"GB/s", gbps}}}});
    extra.push_back({{"name", "GFLOP/s"}, {"ph", "C"}, {"pid", 1}, {"ts", ts + dur}, {"args", {{"GFLOP/s", 0}}}});
    extra.push_back({{"name", "GB/s"}, {"ph", "C"}, {"pid", 1}, {"ts", ts + dur}, {"args", {{"GB/s", 0}}}});
  }
  for (auto& e : extra) events.push_back(std::move(e));
  nlohmann::json doc;
  doc["traceEvents"] = std::move(events);
  doc["displayTimeUnit"] = "ms";
  doc["otherData"] = {{"device", device}, {"generator", "pagc"}};
  if (!profile.is_null()) doc["otherData"]["profile"] = profile;
  return doc.dump();
}

void write_chrome_trace(const std::string& path, const std::vector<DispatchRecord>& records,
                        const std::string& device, const nlohmann::json& profile) {
  write_file_atomic(path, chrome_trace_json(records, device, profile));
}

}  // namespace pagc
