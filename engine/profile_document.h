#pragma once
// A whole profile as data (`pagc profile --json`): what ran (device, driver, model, input: free
// JSON the caller fills), every dispatch's record with its time in every timed run, and the
// device peaks when they were measured. `pagc profile --compare` reads two of them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/dispatch_record.h"
#include "engine/device_peaks.h"
#include "engine/profile_report.h"

namespace pagc {

struct ProfileDocument {
  nlohmann::json info = nlohmann::json::object();  // device, driver, model, input, ...
  std::vector<DispatchRecord> dispatches;          // gpu_ms: the median over the runs
  std::vector<std::vector<double>> run_ms;         // [dispatch][run]
  bool has_peaks = false;
  DevicePeaks peaks;

  size_t runs() const { return run_ms.empty() ? 0 : run_ms[0].size(); }
  // Per run, the summed time of the dispatches in each group (the same keys as group_records).
  std::map<std::string, std::vector<double>> group_run_ms(GroupBy by) const;
};

double median_of(std::vector<double> v);
// From the records of every timed run (the same dispatches each time; Internal error otherwise).
ProfileDocument profile_from_runs(const std::vector<std::vector<DispatchRecord>>& runs, nlohmann::json info);

nlohmann::json profile_to_json(const ProfileDocument& doc);
// Throws pagc::Error (BadFile) saying what is missing or inconsistent.
ProfileDocument profile_from_json(const nlohmann::json& j);
// Atomic write / read with BadFile errors naming the path.
void write_profile_json(const std::string& path, const ProfileDocument& doc);
ProfileDocument read_profile_json(const std::string& path);

// "device, model, input HxW, N dispatches, R run(s)" from the document's info (a field that is
// missing reads "?"; one that is not a string is shown as JSON).
std::string describe_profile(const ProfileDocument& doc);

// The key group_records uses for `r` under `by`.
std::string group_key(const DispatchRecord& r, GroupBy by);

}  // namespace pagc
