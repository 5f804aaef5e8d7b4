#pragma once
// The synthetic rooms' random numbers: SplitMix64 (Steele, Lea, Flood 2014; the seeding generator
// of xoshiro). Its whole definition is the three lines of next(): 64-bit integer adds, xors,
// shifts and multiplies, so a seed gives the same sequence on every platform and compiler.
// std::mt19937_64 would be portable too, but the standard library's distributions
// (uniform_real_distribution, ...) are not, so every conversion to a real number is written here:
// uniform() = (next() >> 11)·2⁻⁵³, exact in double, in [0, 1).
//
// Draw order: never draw twice in one unsequenced expression. C++ leaves the order of a call's
// arguments and of an operator's operands unspecified, and GCC and clang differ:
// Vec3(r.uniform(), r.uniform(), r.uniform()) gave other rooms when built with clang (found by the
// clang ASan build). Each draw is its own statement, or inside &&, ||, ?: or a braced list, which
// are sequenced. The sites that had two draws in one expression now draw in the order GCC gave
// them (a vector's last component first: random_vectors.h), so the rooms are still the ones the
// shipped model was trained and tested on, checked bit for bit on 600 rooms of both styles.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pagc::synth {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  // [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // [lo, hi)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // {lo, ..., hi} (inclusive), by multiply-shift on 32 bits: no modulo bias worth noting for
  // the small ranges used here (< 2⁻²⁰).
  int uniform_int(int lo, int hi) {
    const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(((next() >> 32) * span) >> 32);
  }
  bool chance(double p) { return uniform() < p; }
  // Index drawn with probability weights[i]/Σweights.
  size_t pick(const std::vector<double>& weights) {
    double total = 0.0;
    for (double w : weights) total += w;
    double u = uniform() * total;
    for (size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) return i;
      u -= weights[i];
    }
    return weights.size() - 1;
  }

 private:
  uint64_t state_;
};

// Stateless 64-bit mix (SplitMix64's finaliser) for per-texel hashing.
inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The stream of one generator stage: the realistic style's stages (room_dressing.cpp) seed theirs
// the way room_generator.cpp seeds the plain stages (tags 1..8), with tags of their own.
inline SplitMix64 stage_stream(uint64_t seed, uint64_t tag) {
  return SplitMix64(mix64(seed ^ (0xA0761D6478BD642FULL * tag)));
}

}  // namespace pagc::synth
