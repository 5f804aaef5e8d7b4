#pragma once
// A compute pipeline built from an embedded shader, with specialization constants, a push
// constant block and a descriptor set layout derived from the binding kinds.
#include <volk.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pagc {

enum class BindKind {
  Storage,       // storage buffer (SSBO)
  UniformTexel,  // RGBA32F uniform texel buffer (samplerBuffer): the fast read path on lavapipe
};

struct PipelineDesc {
  std::string shader;                                // shaders/<shader>.comp
  std::vector<BindKind> bindings;                    // binding i of set 0
  std::vector<std::pair<uint32_t, uint32_t>> spec;   // (constant_id, 32-bit value)
  uint32_t push_size = 0;                            // bytes of the push-constant block

  PipelineDesc& constant(uint32_t id, uint32_t value) {
    spec.emplace_back(id, value);
    return *this;
  }
  PipelineDesc& constant_f(uint32_t id, float value);
  std::string key() const;
};

struct Pipeline {
  PipelineDesc desc;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  double create_ms = 0;  // driver compile time (JIT on lavapipe), for load-time profiles
};

}  // namespace pagc
