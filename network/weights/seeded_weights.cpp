#include "network/weights/seeded_weights.h"

#include <cmath>
#include <cstring>
#include <set>

#include "base/error.h"

namespace pagc {
namespace {

constexpr uint64_t kGamma = 0x9E3779B97F4A7C15ull;

struct Rule {
  const char* suffix;
  enum Cond { None, Ndim1, BnBias } cond;
  bool fan;
  double a, b;  // fan rules: b is the gain
};

// Same table, same order as tools/reference/seeded_init.py RULES.
const Rule kRules[] = {
    {".norm1.weight", Rule::None, false, 1.0, 0.2},
    {".norm2.weight", Rule::None, false, 1.0, 0.2},
    {".norm1.bias", Rule::None, false, 0.0, 0.1},
    {".norm2.bias", Rule::None, false, 0.0, 0.1},
    {".running_mean", Rule::None, false, 0.0, 0.1},
    {".running_var", Rule::None, false, 1.0, 0.3},
    {"weight", Rule::Ndim1, false, 1.0, 0.2},
    {"bias", Rule::BnBias, false, 0.0, 0.1},
    {".dattn.offset_proj.bias", Rule::None, false, 0.0, 1.5},
    {".dattn.offset_proj.weight", Rule::None, true, 0.0, 0.5},
    {".dattn.A_proj.bias", Rule::None, false, 0.0, 1.0},
    {".dattn.A_proj.weight", Rule::None, true, 0.0, 2.0},
    {".dattn.wm_proj.weight", Rule::None, true, 0.0, 0.75},
    {".mlp.dwconv.0.weight", Rule::None, true, 0.0, 1.5},
    {".mlp.linear2.0.weight", Rule::None, true, 0.0, 1.0},
    {".4.1.weight", Rule::None, true, 0.0, 1.5},
    {".7.weight", Rule::None, true, 0.0, 1.5},
    {".fuse.0.weight", Rule::None, true, 0.0, 1.5},
    {".proj.3.weight", Rule::None, true, 0.0, 1.5},
    {".head.2.weight", Rule::None, true, 0.0, 1.5},
    {"weight", Rule::None, true, 0.0, 1.0},
    {"bias", Rule::None, false, 0.0, 0.05},
};

bool ends_with(const std::string& s, const char* suffix) {
  const size_t n = std::char_traits<char>::length(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

uint64_t splitmix64(uint64_t state, uint64_t i) {
  uint64_t z = state + (i + 1) * kGamma;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

uint64_t seeded_fnv1a64(const std::string& s) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

HostWeights seeded_weights(const ModelConfig& config, uint64_t seed) {
  const auto specs = expected_tensors(config);
  std::set<std::string> keys;
  for (const auto& s : specs) keys.insert(s.name);
  HostWeights w;
  for (const TensorSpec& spec : specs) {
    if (spec.optional) continue;
    const std::vector<int64_t> shape(spec.shape.begin(), spec.shape.end());
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    double a = 0, b = 0;
    bool found = false;
    for (const Rule& r : kRules) {
      if (!ends_with(spec.name, r.suffix)) continue;
      if (r.cond == Rule::Ndim1 && shape.size() != 1) continue;
      if (r.cond == Rule::BnBias &&
          !keys.count(spec.name.substr(0, spec.name.size() - 4) + "running_var"))
        continue;
      a = r.a;
      b = r.fan ? r.b * std::sqrt(3.0 / static_cast<double>(n / shape[0])) : r.b;
      found = true;
      break;
    }
    if (!found) throw Error(ErrorKind::Internal, "seeded init: no rule for '" + spec.name + "'");
    const uint64_t state = seed ^ seeded_fnv1a64(spec.name);
    HostTensor t;
    t.shape = shape;
    t.data.resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
      const uint64_t x = splitmix64(state, static_cast<uint64_t>(i));
      const double u = static_cast<double>(x >> 40) * (1.0 / 16777216.0);
      const double tt = 2.0 * u - 1.0;
      volatile double bt = b * tt;  // two roundings, as numpy does: never fused into an FMA
      t.data[i] = static_cast<float>(a + bt);
    }
    w.set(spec.name, std::move(t));
  }
  return w;
}

uint64_t weights_digest(const HostWeights& w) {
  uint64_t total = 0;
  for (const auto& [name, t] : w.all()) {
    uint64_t d = 0;
    for (size_t i = 0; i < t.data.size(); ++i) {
      uint32_t bits;
      std::memcpy(&bits, &t.data[i], 4);
      d += static_cast<uint64_t>(bits) * (2 * static_cast<uint64_t>(i) + 1);
    }
    total += seeded_fnv1a64(name) ^ d;
  }
  return total;
}

}  // namespace pagc
