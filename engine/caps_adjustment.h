#pragma once
// ContextOptions::adjust_caps may only lower what the driver reported: a limit down, an offset
// alignment up (a power of two, so a multiple of the reported one), a feature off. Raising any
// of them would have the kernels use what the device does not have (a validation error or a
// wrong result on the device, not a test of a fallback), so the Context refuses it.
#include <string>

#include "engine/device_caps.h"

namespace pagc {

// Empty when `adjusted` only lowers `reported`; else one phrase per change that does not, e.g.
// "raised max_texel_buffer_elements from 65536 to 131072", "turned push_descriptors on".
// The device's identity (name, type, driver, ids, versions, timestamp period), its subgroup size
// and the limits profile's name must stay as they are. A known loop_iteration_cap may only get
// tighter; the other quirks (workarounds that cost only speed when off) may change either way.
// The Context also checks pagc's own requirements again after the adjustment.
std::string caps_adjustment_problems(const DeviceCaps& reported, const DeviceCaps& adjusted);

}  // namespace pagc
