#pragma once
// The driver's own statistics of a compiled pipeline (VK_KHR_pipeline_executable_properties):
// per executable (a driver may compile one pipeline into several), named values such as
// instruction counts, registers and spills. The names are the driver's; pagc does not interpret
// them. Empty where the device lacks the extension (lavapipe and SwiftShader here).
#include <string>
#include <vector>

namespace pagc {

class Context;
struct Pipeline;

struct ExecutableStatistic {
  std::string name, description;
  double value = 0;  // booleans as 0 / 1
};

struct PipelineExecutableStats {
  std::string shader;      // the pipeline's shader name
  std::string executable;  // the driver's name for the executable
  std::vector<ExecutableStatistic> statistics;
};

std::vector<PipelineExecutableStats> pipeline_executable_statistics(Context& ctx, const Pipeline& pipeline);

}  // namespace pagc
