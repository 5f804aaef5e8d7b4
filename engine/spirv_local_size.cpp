#include "engine/spirv_local_size.h"

#include <map>
#include <string>

#include "base/error.h"

namespace pagc {
namespace {
// SPIR-V opcodes, decorations and execution modes (the SPIR-V specification, section 3).
constexpr uint32_t kMagic = 0x07230203;
constexpr uint32_t kOpExecutionMode = 16, kOpExecutionModeId = 331, kOpDecorate = 71;
constexpr uint32_t kOpConstant = 43, kOpConstantComposite = 44, kOpSpecConstant = 50, kOpSpecConstantComposite = 51;
constexpr uint32_t kDecorationSpecId = 1, kDecorationBuiltIn = 11, kBuiltInWorkgroupSize = 25;
constexpr uint32_t kModeLocalSize = 17, kModeLocalSizeId = 38;
}  // namespace

std::array<uint32_t, 3> spirv_local_size(const uint32_t* words, size_t n,
                                         const std::vector<std::pair<uint32_t, uint32_t>>& spec) {
  if (n < 5 || words[0] != kMagic) throw Error(ErrorKind::Internal, "not a SPIR-V module");
  std::map<uint32_t, uint32_t> spec_id_of, value_of;  // result id -> SpecId / scalar value
  std::map<uint32_t, std::array<uint32_t, 3>> composite_of;
  uint32_t workgroup_size_id = 0;
  std::array<uint32_t, 3> local{}, local_ids{};
  bool has_local = false, has_local_ids = false;
  for (size_t i = 5; i < n;) {
    const uint32_t count = words[i] >> 16, op = words[i] & 0xffff;
    if (count == 0 || i + count > n) throw Error(ErrorKind::Internal, "malformed SPIR-V instruction stream");
    const uint32_t* w = words + i;
    if (op == kOpDecorate && count >= 4) {
      if (w[2] == kDecorationSpecId) spec_id_of[w[1]] = w[3];
      if (w[2] == kDecorationBuiltIn && w[3] == kBuiltInWorkgroupSize) workgroup_size_id = w[1];
    } else if (op == kOpExecutionMode && count >= 6 && w[2] == kModeLocalSize) {
      local = {w[3], w[4], w[5]};
      has_local = true;
    } else if (op == kOpExecutionModeId && count >= 6 && w[2] == kModeLocalSizeId) {
      local_ids = {w[3], w[4], w[5]};
      has_local_ids = true;
    } else if ((op == kOpConstant || op == kOpSpecConstant) && count >= 4) {
      value_of[w[2]] = w[3];
    } else if ((op == kOpConstantComposite || op == kOpSpecConstantComposite) && count >= 6) {
      composite_of[w[2]] = {w[3], w[4], w[5]};
    }
    i += count;
  }
  std::map<uint32_t, uint32_t> overrides(spec.begin(), spec.end());
  auto value = [&](uint32_t id) {
    if (auto s = spec_id_of.find(id); s != spec_id_of.end())
      if (auto o = overrides.find(s->second); o != overrides.end()) return o->second;
    auto v = value_of.find(id);
    if (v == value_of.end()) throw Error(ErrorKind::Internal, "SPIR-V workgroup size refers to a non-constant");
    return v->second;
  };
  if (workgroup_size_id) {
    auto c = composite_of.find(workgroup_size_id);
    if (c == composite_of.end()) throw Error(ErrorKind::Internal, "SPIR-V WorkgroupSize is not a composite constant");
    return {value(c->second[0]), value(c->second[1]), value(c->second[2])};
  }
  if (has_local_ids) return {value(local_ids[0]), value(local_ids[1]), value(local_ids[2])};
  if (has_local) return local;
  throw Error(ErrorKind::Internal, "the SPIR-V module declares no workgroup size");
}

}  // namespace pagc
