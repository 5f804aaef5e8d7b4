#pragma once
// Device peaks (engine/device_peaks.h) are measured once per device, driver and build and kept as
// JSON beside the pipeline cache (device_peaks_VVVV_DDDD.json), keyed like it (vendor, device,
// driver version, pipelineCacheUUID, shader build hash) plus what changes the numbers without
// changing the driver: the limits profile and lavapipe's LP_NUM_THREADS.
#include <string>

#include "engine/device_caps.h"
#include "engine/device_peaks.h"
#include "engine/device_peaks_json.h"

namespace pagc {

class Context;

std::string device_peaks_key(const DeviceCaps& caps);

// The cached peaks when the file beside ctx's pipeline cache has this key, else measures them and
// writes that file (a failed write is a warning). `remeasure` ignores the file; a context without
// an on-disk cache (cache dir "-") always measures.
DevicePeaks load_or_measure_device_peaks(Context& ctx, bool remeasure = false);

}  // namespace pagc
