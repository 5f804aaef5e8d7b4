// libFuzzer target: pagc.config JSON text. Parsing either succeeds or throws pagc::Error; a
// parsed config either validates or throws pagc::Error, and a valid one lists its tensors and
// survives a to_json round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <string>

#include "network/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<std::string> warnings;
    pagc::ModelConfig c = pagc::parse_model_config(text, &warnings);
    // Decoder presence is not part of the JSON: exercise each combination from the first byte.
    const unsigned bits = size ? data[0] : 7u;
    c.decoders = {(bits & 1u) != 0, (bits & 2u) != 0, (bits & 4u) != 0};
    pagc::validate(c);
    const auto tensors = pagc::expected_tensors(c);
    if (tensors.empty()) __builtin_trap();
    const std::string j = pagc::to_json(c);
    pagc::ModelConfig back = pagc::parse_model_config(j);
    back.decoders = c.decoders;
    if (pagc::to_json(back) != j) __builtin_trap();
    (void)pagc::describe(c);
  } catch (const pagc::Error&) {
  }
  return 0;
}
