#include "network/model_calibration.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "network/weights/safetensors.h"

namespace pagc {
namespace {

using json = nlohmann::json;

constexpr const char* kMetadataKey = "pagc.calibration";
constexpr int kMaxJsonDepth = 6;  // {"sweep": [{"w_max": ...}]} nests 3

[[noreturn]] void calibration_fail(const std::string& msg) {
  throw Error(ErrorKind::BadFile, std::string(kMetadataKey) + ": " + msg);
}

// A JSON value for a message: escaped (dump with ASCII output) and cut to 60 characters.
std::string shown(const json& v) {
  std::string s = v.dump(-1, ' ', true, json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

}  // namespace

ModelCalibration parse_calibration_json(const std::string& text) {
  json j;
  try {
    j = json::parse(text, [](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth) calibration_fail("nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      return true;
    });
  } catch (const json::exception& e) {
    // "[json.exception.parse_error.101] parse error at ..." -> "parse error at ..."; dump() escapes it
    std::string what = e.what();
    const auto close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
    calibration_fail("not valid JSON: " + shown(json(what)));
  }
  if (!j.is_object()) calibration_fail("must be a JSON object, found " + shown(j));
  ModelCalibration c;
  if (auto it = j.find("fusion_weight_max"); it != j.end()) {
    if (!it->is_number()) calibration_fail("'fusion_weight_max' must be a number, found " + shown(*it));
    const double v = it->get<double>();
    if (!(std::isfinite(v) && v > 0 && v <= 1))
      calibration_fail("'fusion_weight_max' must be in (0, 1], found " + shown(*it));
    c.fusion_weight_max = v;
  }
  if (auto it = j.find("tuning_set"); it != j.end()) {
    if (!it->is_string()) calibration_fail("'tuning_set' must be a string, found " + shown(*it));
    c.tuning_set = it->get<std::string>();
  }
  return c;
}

ModelCalibration load_model_calibration(const SafeTensors& st) {
  const auto& meta = st.metadata();
  const auto it = meta.find(kMetadataKey);
  if (it == meta.end()) return {};
  try {
    return parse_calibration_json(it->second);
  } catch (const Error& e) {
    throw Error(e.kind(), "safetensors '" + st.path() + "': " + e.what());  // as pagc.config errors
  }
}

std::string calibration_json(const ModelCalibration& calibration) {
  json j = json::object();
  if (calibration.fusion_weight_max) j["fusion_weight_max"] = *calibration.fusion_weight_max;
  if (!calibration.tuning_set.empty()) j["tuning_set"] = calibration.tuning_set;
  return j.dump();
}

}  // namespace pagc
