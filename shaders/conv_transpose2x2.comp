#version 450
#extension GL_GOOGLE_include_directive : require
// ConvTranspose2d k2 s2, no padding, token-major: one GEMM over the input pixels,
//   Y[m, n] = act(sum_k X[m, k] · Wp[n, k] + bias[n % COUT]),  m = i·W + j,  n = (a·2 + c)·COUT + o,
// whose rows are scattered on store to out[(2i+a)·2W + 2j + c, c_off + o] (a channel slice of
// width LDC, so the decoder's concat needs no copy). Wp is the host-repacked weight [4·COUT, K].
// Generic path (any K): scalar SSBO loads. Each invocation keeps an RM×TN register tile (RM
// pixels 64 apart, TN consecutive columns) so every loaded value feeds several multiply-adds.
#include "activation.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint N = 4;     // 4·COUT
layout(constant_id = 1) const uint K = 1;     // Cin
layout(constant_id = 2) const uint WIN = 1;   // input width
layout(constant_id = 3) const uint LDC = 1;   // output row stride (floats)
layout(constant_id = 4) const uint COUT = 1;
layout(constant_id = 5) const uint HAS_BIAS = 0;
layout(constant_id = 6) const uint ACT = 0;
const uint RM = 4;
const uint TN = 8;

layout(std430, binding = 0) readonly buffer X_ { float X[]; };
layout(std430, binding = 1) readonly buffer W_ { float Wp[]; };
layout(std430, binding = 2) readonly buffer B_ { float bias[]; };
layout(std430, binding = 3) buffer Y_ { float Y[]; };
layout(push_constant) uniform P { uint M; uint c_off; } p;

void main() {
  const uint base = gl_WorkGroupID.x * 64u * RM + gl_LocalInvocationID.x;
  const uint n0 = gl_WorkGroupID.y * TN;
  uint arow[RM];
  for (uint r = 0; r < RM; ++r) arow[r] = min(base + r * 64u, p.M - 1u) * K;  // clamped; not stored
  uint wrow[TN];
  for (uint t = 0; t < TN; ++t) wrow[t] = min(n0 + t, N - 1u) * K;
  float acc[RM][TN];
  for (uint r = 0; r < RM; ++r)
    for (uint t = 0; t < TN; ++t) acc[r][t] = 0.0;
  for (uint k = 0; k < K; ++k) {
    float a[RM];
    for (uint r = 0; r < RM; ++r) a[r] = X[arow[r] + k];
    for (uint t = 0; t < TN; ++t) {
      const float w = Wp[wrow[t] + k];
      for (uint r = 0; r < RM; ++r) acc[r][t] += a[r] * w;
    }
  }
  for (uint r = 0; r < RM; ++r) {
    const uint m = base + r * 64u;
    if (m >= p.M) break;
    const uint i = m / WIN, j = m - i * WIN;
    for (uint t = 0; t < TN; ++t) {
      const uint n = n0 + t;
      if (n >= N) break;
      const uint q = n / COUT, o = n - q * COUT;
      const uint orow = (2u * i + (q >> 1)) * (2u * WIN) + 2u * j + (q & 1u);
      float v = acc[r][t];
      if (HAS_BIAS != 0u) v += bias[o];
      Y[orow * LDC + p.c_off + o] = pagc_act(v, ACT);
    }
  }
}
