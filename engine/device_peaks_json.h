#pragma once
// Device peaks (engine/device_peaks.h) as JSON: the peaks cache file and a profile document's
// "peaks" both use this form. Host-only (no Vulkan), so the file readers can be fuzzed.
#include <nlohmann/json.hpp>

#include "engine/device_peaks.h"

namespace pagc {

nlohmann::json device_peaks_to_json(const DevicePeaks& peaks);
// Throws pagc::Error (BadFile) naming what is missing or malformed.
DevicePeaks device_peaks_from_json(const nlohmann::json& j);

}  // namespace pagc
