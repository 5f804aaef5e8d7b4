#pragma once
// Deterministic procedural noise for the synthetic textures: integer-lattice hashing through
// SplitMix64's finaliser (synth_rng.h), so the same seed and point give the same value anywhere.
#include <cstdint>

namespace pagc::synth {

// Uniform in [0, 1) for an integer lattice point.
double lattice_hash(int64_t x, int64_t y, int64_t z, uint64_t seed);
// Value noise in [0, 1): smoothstep-weighted trilinear blend of the lattice hashes.
double value_noise(double x, double y, double z, uint64_t seed);
// Sum of `octaves` value-noise layers (frequency ×2, amplitude ×½ each), normalised to [0, 1).
double fractal_noise(double x, double y, double z, uint64_t seed, int octaves);

}  // namespace pagc::synth
