#pragma once
// Helpers for the network golden tests (tests/data/README.md): pooled fingerprints, the
// 1-D decoder layout change, digests (the input image is panorama/test_pattern.h).
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/image_input.h"

namespace pagc::test {

// avg_pool2d(·, k) over H and W of an H×W×C (HWC) tensor: (H/k)×(W/k)×C.
std::vector<float> avg_pool_hwc(const std::vector<float>& x, int H, int W, int C, int k);
// L×C (the engine's token-major 1-D tensors) → C×L (the golden files' layout).
std::vector<float> transpose_lc(const std::vector<float>& lc, size_t C);
// FNV-1a 64 of bytes (the image digest stored as pagc.image_fnv1a64).
uint64_t fnv1a64(const std::vector<uint8_t>& bytes);
// "0x…" metadata value → number; throws std::invalid_argument on anything else.
uint64_t parse_hex_u64(const std::string& s);

}  // namespace pagc::test
