# Turns one SPIR-V binary into a C++ source holding it as a uint32_t array.
file(READ ${SPV} HEX HEX)
string(LENGTH "${HEX}" LEN)
math(EXPR WORDS "${LEN} / 8")
# SPIR-V is little-endian words; regroup bytes b0b1b2b3 -> 0xb3b2b1b0.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," BODY "${HEX}")
file(WRITE ${CPP} "#include <cstddef>\n#include <cstdint>\nnamespace pagc::shaders {\n"
  "extern const uint32_t spv_${ID}[];\nextern const size_t spv_${ID}_words;\n"
  "const uint32_t spv_${ID}[] = {${BODY}};\nconst size_t spv_${ID}_words = ${WORDS};\n}\n")
