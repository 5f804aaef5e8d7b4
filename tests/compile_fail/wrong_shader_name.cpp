// Must not compile: ops name their shader through the generated ShaderId enum, so a shader that
// does not exist is a build error (tests/CMakeLists.txt: compile_fail_wrong_shader_name).
#include "engine/pipeline.h"

pagc::PipelineDesc misspelt() {
  pagc::PipelineDesc d;
  d.shader = pagc::ShaderId::background_fuison;
  return d;
}
