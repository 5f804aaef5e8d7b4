#pragma once
// Sensor noise in linear light, after exposure: each channel value x gets
//   x + σ(x)·(√(1−f)·n_shared + √f·n_c),   σ(x)² = shot·max(x, 0) + read²
// (shot: photon noise, variance proportional to the signal; read: the signal-independent floor),
// with n_shared one standard normal per pixel (luminance noise, equal in R, G and B) and n_c one per
// channel (chroma noise, the fraction f = chroma of the variance). The normals are hashed from
// (seed, pixel, channel), not drawn from a stream, so a pixel's noise does not depend on the
// others; each is a sum of four 16-bit uniforms scaled to unit variance (Irwin–Hall: tails cut at
// ±3.46σ, no libm, the same on every platform).
#include <cstdint>

#include "synth/float_rgb_image.h"

namespace pagc::synth {

// Standard normal approximation from 64 hashed bits (mean 0, variance 1).
double normal_from_bits(uint64_t bits);

void add_sensor_noise(FloatRgbImage& img, double shot, double read, double chroma, uint64_t seed);

}  // namespace pagc::synth
