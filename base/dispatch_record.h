#pragma once
// What a profiled submission reports for one dispatch (pagc::Result::dispatches, pagc profile):
// plain data, so the public API can hand it out without the engine's Vulkan headers.
#include <cstdint>
#include <string>

namespace pagc {

struct DispatchRecord {
  std::string op, stage;
  uint32_t groups[3] = {1, 1, 1};
  uint64_t flops = 0, bytes = 0;
  bool barrier_before = false;
  double gpu_ms = -1.0;  // from timestamps after a profiled submit; -1 when unknown
  double start_ms = -1.0;
  uint64_t declared_invocations = 0;  // groups × the pipeline's workgroup size
  int64_t invocations = -1;           // compute invocations the driver counted; -1 when not queried
};

}  // namespace pagc
