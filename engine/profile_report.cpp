#include "engine/profile_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

std::string chrome_trace_json(const std::vector<DispatchRecord>& records, const std::string& device) {
  nlohmann::json events = nlohmann::json::array();
  for (size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    nlohmann::json e;
    e["name"] = r.op;
    e["cat"] = r.stage.empty() ? "dispatch" : r.stage;
    e["ph"] = "X";
    e["pid"] = 1;
    e["tid"] = 1;
    e["ts"] = std::max(0.0, r.start_ms) * 1000.0;  // microseconds
    e["dur"] = std::max(0.0, r.gpu_ms) * 1000.0;
    e["args"] = {{"index", i},
                 {"stage", r.stage},
                 {"groups", {r.groups[0], r.groups[1], r.groups[2]}},
                 {"flops", r.flops},
                 {"bytes", r.bytes},
                 {"barrier_before", r.barrier_before}};
    events.push_back(std::move(e));
  }
  nlohmann::json doc;
  doc["traceEvents"] = std::move(events);
  doc["displayTimeUnit"] = "ms";
  doc["otherData"] = {{"device", device}, {"generator", "pagc"}};
  return doc.dump();
}

void write_chrome_trace(const std::string& path, const std::vector<DispatchRecord>& records,
                        const std::string& device) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw Error(ErrorKind::BadFile, "cannot write trace file '" + path + "'");
    f << chrome_trace_json(records, device);
    if (!f) throw Error(ErrorKind::BadFile, "writing trace file '" + path + "' failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(ErrorKind::BadFile, "cannot rename trace to '" + path + "': " + ec.message());
}

}  // namespace pagc
