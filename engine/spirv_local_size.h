#pragma once
// The workgroup size a compute shader declares, read from its SPIR-V after specialisation:
// the WorkgroupSize built-in constant when there is one (it overrides the execution mode), else
// LocalSizeId, else LocalSize. Pipeline statistics are checked against groups × this size.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pagc {

// `spec`: (constant_id, 32-bit value) as the pipeline specialises them. Throws pagc::Error
// (Internal) when the module is not SPIR-V or declares no workgroup size.
std::array<uint32_t, 3> spirv_local_size(const uint32_t* words, size_t word_count,
                                         const std::vector<std::pair<uint32_t, uint32_t>>& spec);

}  // namespace pagc
