#include "engine/pipeline_executable_stats.h"

#include "engine/context.h"
#include "engine/vk_check.h"

namespace pagc {

std::vector<PipelineExecutableStats> pipeline_executable_statistics(Context& ctx, const Pipeline& pipeline) {
  std::vector<PipelineExecutableStats> out;
  // The context creates pipelines with VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR only then.
  if (!ctx.caps().pipeline_executable_info || !vkGetPipelineExecutablePropertiesKHR ||
      !vkGetPipelineExecutableStatisticsKHR)
    return out;
  VkPipelineInfoKHR info{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
  info.pipeline = pipeline.pipeline;
  uint32_t count = 0;
  vk_check(vkGetPipelineExecutablePropertiesKHR(ctx.device(), &info, &count, nullptr),
           "vkGetPipelineExecutablePropertiesKHR");
  std::vector<VkPipelineExecutablePropertiesKHR> props(count, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR});
  vk_check(vkGetPipelineExecutablePropertiesKHR(ctx.device(), &info, &count, props.data()),
           "vkGetPipelineExecutablePropertiesKHR");
  props.resize(count);
  for (uint32_t e = 0; e < count; ++e) {
    VkPipelineExecutableInfoKHR ei{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
    ei.pipeline = pipeline.pipeline;
    ei.executableIndex = e;
    uint32_t n = 0;
    vk_check(vkGetPipelineExecutableStatisticsKHR(ctx.device(), &ei, &n, nullptr), "vkGetPipelineExecutableStatisticsKHR");
    std::vector<VkPipelineExecutableStatisticKHR> stats(n, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
    vk_check(vkGetPipelineExecutableStatisticsKHR(ctx.device(), &ei, &n, stats.data()),
             "vkGetPipelineExecutableStatisticsKHR");
    stats.resize(n);
    PipelineExecutableStats pe;
    pe.shader = pipeline.desc.shader_name();
    pe.executable = props[e].name;
    for (const auto& s : stats) {
      ExecutableStatistic st;
      st.name = s.name;
      st.description = s.description;
      switch (s.format) {
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: st.value = s.value.b32 ? 1 : 0; break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: st.value = static_cast<double>(s.value.i64); break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: st.value = static_cast<double>(s.value.u64); break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR: st.value = s.value.f64; break;
        default: continue;  // a format added after this pagc: skipped, not misread
      }
      pe.statistics.push_back(std::move(st));
    }
    out.push_back(std::move(pe));
  }
  return out;
}

}  // namespace pagc
