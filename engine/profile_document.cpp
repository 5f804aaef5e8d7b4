#include "engine/profile_document.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/json_integer.h"
#include "engine/device_peaks_json.h"

namespace pagc {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string group_key(const DispatchRecord& r, GroupBy by) {
  std::string key = by == GroupBy::Op ? r.op : r.stage;
  if (by == GroupBy::TopStage) key = key.substr(0, key.find('.'));
  return key.empty() ? "(none)" : key;
}

std::map<std::string, std::vector<double>> ProfileDocument::group_run_ms(GroupBy by) const {
  std::map<std::string, std::vector<double>> out;
  for (size_t d = 0; d < dispatches.size(); ++d) {
    auto& v = out[group_key(dispatches[d], by)];
    v.resize(run_ms[d].size(), 0.0);
    for (size_t r = 0; r < run_ms[d].size(); ++r) v[r] += std::max(0.0, run_ms[d][r]);
  }
  return out;
}

ProfileDocument profile_from_runs(const std::vector<std::vector<DispatchRecord>>& runs, nlohmann::json info) {
  if (runs.empty() || runs[0].empty()) throw Error(ErrorKind::Internal, "a profile needs at least one run with dispatches");
  ProfileDocument doc;
  doc.info = std::move(info);
  doc.dispatches = runs.back();
  doc.run_ms.assign(doc.dispatches.size(), {});
  for (const auto& run : runs) {
    if (run.size() != doc.dispatches.size())
      throw Error(ErrorKind::Internal, "the number of profiled dispatches changed between runs");
    for (size_t d = 0; d < run.size(); ++d) doc.run_ms[d].push_back(run[d].gpu_ms);
  }
  for (size_t d = 0; d < doc.dispatches.size(); ++d) doc.dispatches[d].gpu_ms = median_of(doc.run_ms[d]);
  return doc;
}

nlohmann::json profile_to_json(const ProfileDocument& doc) {
  nlohmann::json ds = nlohmann::json::array();
  for (size_t i = 0; i < doc.dispatches.size(); ++i) {
    const auto& r = doc.dispatches[i];
    nlohmann::json d = {{"op", r.op},
                        {"stage", r.stage},
                        {"groups", {r.groups[0], r.groups[1], r.groups[2]}},
                        {"flops", r.flops},
                        {"bytes", r.bytes},
                        {"barrier_before", r.barrier_before},
                        {"gpu_ms", r.gpu_ms},
                        {"start_ms", r.start_ms},
                        {"run_ms", doc.run_ms[i]},
                        {"declared_invocations", r.declared_invocations}};
    if (r.invocations >= 0) d["invocations"] = r.invocations;  // pipeline statistics, where the driver has them
    ds.push_back(std::move(d));
  }
  nlohmann::json j = {{"format", "pagc-profile"}, {"version", 1}, {"info", doc.info}, {"dispatches", ds}};
  if (doc.has_peaks) j["peaks"] = device_peaks_to_json(doc.peaks);
  return j;
}

namespace {

// A whole-number field of a profile read from a file: refused unless it fits T (json_integer.h).
template <typename T>
T integer_field(const nlohmann::json& v, const std::string& what) {
  if (const auto t = json_integer<T>(v)) return *t;
  std::string shown = v.dump();
  if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
  throw Error(ErrorKind::BadFile, what + " must be a whole number from " + std::to_string(std::numeric_limits<T>::min()) +
                                      " to " + std::to_string(std::numeric_limits<T>::max()) + ", not " + shown);
}

std::string info_text(const nlohmann::json& info, const char* key) {
  if (!info.is_object() || !info.contains(key)) return "?";
  const auto& v = info[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

}  // namespace

std::string describe_profile(const ProfileDocument& doc) {
  return info_text(doc.info, "device") + ", " + info_text(doc.info, "model") + ", input " + info_text(doc.info, "input") +
         ", " + std::to_string(doc.dispatches.size()) + " dispatches, " + std::to_string(doc.runs()) + " run(s)";
}

ProfileDocument profile_from_json(const nlohmann::json& j) {
  try {
    if (j.value("format", std::string()) != "pagc-profile")
      throw Error(ErrorKind::BadFile, "not a pagc profile (no \"format\": \"pagc-profile\")");
    if (j.at("version") != 1)
      throw Error(ErrorKind::BadFile, "pagc profile version " + j.at("version").dump() + " (this pagc reads 1)");
    ProfileDocument doc;
    doc.info = j.at("info");
    if (!doc.info.is_object()) throw Error(ErrorKind::BadFile, "the profile's \"info\" is not an object");
    size_t runs = 0;
    for (const auto& d : j.at("dispatches")) {
      DispatchRecord r;
      const std::string at = "dispatch " + std::to_string(doc.dispatches.size()) + ": ";
      r.op = d.at("op").get<std::string>();
      r.stage = d.at("stage").get<std::string>();
      for (int k = 0; k < 3; ++k) r.groups[k] = integer_field<uint32_t>(d.at("groups").at(k), at + "groups[" + std::to_string(k) + "]");
      r.flops = integer_field<uint64_t>(d.at("flops"), at + "flops");
      r.bytes = integer_field<uint64_t>(d.at("bytes"), at + "bytes");
      r.barrier_before = d.at("barrier_before").get<bool>();
      r.gpu_ms = d.at("gpu_ms").get<double>();
      r.start_ms = d.at("start_ms").get<double>();
      if (d.contains("declared_invocations"))
        r.declared_invocations = integer_field<uint64_t>(d["declared_invocations"], at + "declared_invocations");
      if (d.contains("invocations")) r.invocations = integer_field<int64_t>(d["invocations"], at + "invocations");
      auto run_ms = d.at("run_ms").get<std::vector<double>>();
      if (doc.dispatches.empty()) runs = run_ms.size();
      if (run_ms.size() != runs || runs == 0)
        throw Error(ErrorKind::BadFile, "dispatch " + std::to_string(doc.dispatches.size()) + " has " +
                                            std::to_string(run_ms.size()) + " run times, the first has " +
                                            std::to_string(runs));
      doc.dispatches.push_back(std::move(r));
      doc.run_ms.push_back(std::move(run_ms));
    }
    if (doc.dispatches.empty()) throw Error(ErrorKind::BadFile, "the profile has no dispatches");
    if (j.contains("peaks")) {
      doc.peaks = device_peaks_from_json(j["peaks"]);
      doc.has_peaks = true;
    }
    return doc;
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::BadFile, std::string("malformed pagc profile: ") + e.what());
  }
}

void write_profile_json(const std::string& path, const ProfileDocument& doc) {
  write_file_atomic(path, profile_to_json(doc).dump(1) + "\n");
}

ProfileDocument read_profile_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorKind::BadFile, "cannot read profile '" + path + "'");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::BadFile, "profile '" + path + "' is not JSON: " + e.what());
  }
  try {
    return profile_from_json(j);
  } catch (const Error& e) {
    throw Error(ErrorKind::BadFile, "profile '" + path + "': " + e.what());
  }
}

}  // namespace pagc
