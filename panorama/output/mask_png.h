#pragma once
// Per-pixel probabilities as 8-bit grey PNGs: the region masks (σ of the background / irregular
// logits) and the fusion weight w (already in [0, 1]).
//
// Level = ⌊255·p + ½⌋ (round half up) with p clamped to [0, 1]; NaN → 0. For logits,
// p = σ(z) = 1/(1 + e^−z) in double (±inf → 0 / 255). So 0.5 is level 128 and level l reads back
// as p within 1/510 of l/255.
#include <cstdint>
#include <string>
#include <vector>

namespace pagc::output {

uint8_t probability_level(double p);

// Row-major height×width. Atomic (atomic_file.h); Error(InvalidArgument) on a size mismatch.
void write_probability_png(const std::string& path, const std::vector<float>& probability, int width,
                           int height);
void write_logit_png(const std::string& path, const std::vector<float>& logits, int width, int height);

}  // namespace pagc::output
