// libFuzzer target: any byte string given to the safetensors reader either opens or throws
// pagc::Error; an opened file's tensors can all be read, and the model-config check and the
// pagc.calibration parse on it either pass or throw pagc::Error. Any other exception, a crash or a sanitizer report is a
// finding.
#include <cstddef>
#include <cstdint>

#include "network/model_calibration.h"
#include "network/model_config.h"
#include "network/weights/safetensors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pagc::SafeTensors st = pagc::SafeTensors::open_memory(data, size, "fuzz");
    for (const auto& name : st.names()) {
      const pagc::TensorInfo& t = st.info(name);
      (void)pagc::shape_string(t.shape);
      (void)st.count_nonfinite(name);
      if (pagc::dtype_is_float_weight(t.dtype)) {
        const auto v = st.float32(name);
        if (v.size() != t.numel) __builtin_trap();
      }
    }
    try {
      const pagc::ModelConfig c = pagc::load_model_config(st);
      (void)pagc::describe(c);
      (void)pagc::to_json(c);
    } catch (const pagc::Error&) {
    }
    try {
      const pagc::ModelCalibration c = pagc::load_model_calibration(st);
      (void)pagc::calibration_json(c);
    } catch (const pagc::Error&) {
    }
  } catch (const pagc::Error&) {
  }
  return 0;
}
