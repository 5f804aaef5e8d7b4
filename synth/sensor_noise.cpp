#include "synth/sensor_noise.h"

#include <algorithm>
#include <cmath>

#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

// SplitMix64's increment: hashing key + k·γ for k = 0, 1, ... is SplitMix64's own sequence.
constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

}  // namespace

double normal_from_bits(uint64_t bits) {
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += (static_cast<double>((bits >> (16 * i)) & 0xFFFF) + 0.5) * 0x1.0p-16;
  return (sum - 2.0) * 1.7320508075688772;  // Var(Σ of 4 U[0,1)) = 1/3
}

void add_sensor_noise(FloatRgbImage& img, double shot, double read, double chroma, uint64_t seed) {
  const uint64_t key = mix64(seed ^ 0x6E6F697365ULL);  // "noise"
  const float shared_w = static_cast<float>(std::sqrt(1.0 - chroma)), chroma_w = static_cast<float>(std::sqrt(chroma));
  const float a = static_cast<float>(shot), b = static_cast<float>(read * read);
  const size_t pixels = static_cast<size_t>(img.width) * img.height;
  for (size_t i = 0; i < pixels; ++i) {
    float* p = img.rgb.data() + 3 * i;
    const float n_shared = static_cast<float>(normal_from_bits(mix64(key + kGolden * (4 * i))));
    for (int c = 0; c < 3; ++c) {
      float n = shared_w * n_shared;
      if (chroma > 0.0) n += chroma_w * static_cast<float>(normal_from_bits(mix64(key + kGolden * (4 * i + 1 + c))));
      p[c] += std::sqrt(a * std::max(p[c], 0.0f) + b) * n;
    }
  }
}

}  // namespace pagc::synth
