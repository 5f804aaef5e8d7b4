#include "engine/device_peaks_json.h"

#include "base/error.h"

namespace pagc {

nlohmann::json device_peaks_to_json(const DevicePeaks& p) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& l : p.lines) lines.push_back({{"name", l.name}, {"value", l.value}, {"unit", l.unit}, {"method", l.method}});
  return {{"key", p.key},
          {"fp32_gflops", p.fp32_gflops},
          {"fp16_gflops", p.fp16_gflops},
          {"read_gbps", p.read_gbps},
          {"copy_gbps", p.copy_gbps},
          {"texel_gbps", p.texel_gbps},
          {"shared_gbps", p.shared_gbps},
          {"dispatch_us", p.dispatch_us},
          {"barrier_us", p.barrier_us},
          {"lines", lines}};
}

DevicePeaks device_peaks_from_json(const nlohmann::json& j) {
  try {
    DevicePeaks p;
    p.key = j.at("key").get<std::string>();
    p.fp32_gflops = j.at("fp32_gflops").get<double>();
    p.fp16_gflops = j.at("fp16_gflops").get<double>();
    p.read_gbps = j.at("read_gbps").get<double>();
    p.copy_gbps = j.at("copy_gbps").get<double>();
    p.texel_gbps = j.at("texel_gbps").get<double>();
    p.shared_gbps = j.at("shared_gbps").get<double>();
    p.dispatch_us = j.at("dispatch_us").get<double>();
    p.barrier_us = j.at("barrier_us").get<double>();
    for (const auto& l : j.at("lines"))
      p.lines.push_back({l.at("name").get<std::string>(), l.at("value").get<double>(), l.at("unit").get<std::string>(),
                         l.at("method").get<std::string>()});
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::BadFile, std::string("device peaks JSON: ") + e.what());
  }
}

}  // namespace pagc
