#pragma once
// What the rolled (fast-start) kernels, gemm_rolled.comp and conv2d_rolled.comp, need of a
// device, and the tiles they take from it: the weights reach every lane by subgroupShuffle, so
// a K block is at most one subgroup of vec4s and a workgroup a whole number of subgroups.
#include <algorithm>
#include <cstdint>
#include <string>

#include "engine/device_caps.h"

namespace pagc::ops {

// Why the device cannot run a rolled kernel ("" = it can).
inline std::string rolled_device_blocker(const DeviceCaps& caps) {
  if (!caps.subgroup_shuffle) return "no subgroup shuffle in compute shaders";
  if (caps.subgroup_size < 4 || caps.subgroup_size > 128) return "subgroup size outside [4, 128]";
  const uint32_t wg = std::max<uint32_t>(64, caps.subgroup_size);
  if (std::min(caps.max_workgroup_invocations, caps.max_workgroup_size[0]) < wg)
    return "maxComputeWorkGroupInvocations or maxComputeWorkGroupSize.x < " + std::to_string(wg);
  return "";
}

// vec4s per K block: 8 (lavapipe's subgroup, where it was measured), at most the subgroup.
inline uint32_t rolled_k_block(const DeviceCaps& caps) { return std::min<uint32_t>(8, caps.subgroup_size); }
// Invocations per workgroup: 64, or one subgroup where that is larger.
inline uint32_t rolled_workgroup(const DeviceCaps& caps) { return std::max<uint32_t>(64, caps.subgroup_size); }

}  // namespace pagc::ops
