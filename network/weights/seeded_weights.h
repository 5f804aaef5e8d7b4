#pragma once
// The project's portable seeded init (docs/SEEDED_WEIGHTS.md), bit-identical to
// tools/reference/seeded_init.py: tests and benchmarks regenerate full-size models from a seed
// instead of shipping weight files.
#include <cstdint>
#include <string>

#include "network/model_config.h"
#include "network/weights/weight_store.h"

namespace pagc {

uint64_t seeded_fnv1a64(const std::string& s);
// Every required tensor of `config` (optional ones such as TransEn `pos` are left out).
HostWeights seeded_weights(const ModelConfig& config, uint64_t seed);
// Order-independent digest of a weight set (docs/SEEDED_WEIGHTS.md §5).
uint64_t weights_digest(const HostWeights& w);

}  // namespace pagc
