#version 450
// Device peak (engine/device_peaks.cpp): fp32 arithmetic throughput. Every invocation runs CHAINS
// independent vec4 mul-add chains, 8 steps unrolled per trip of a short rolled loop (lavapipe
// compiles long rolled bodies poorly). 2 FLOPs per scalar mul-add: lavapipe splits fma() anyway.
// b and c come from push constants so nothing folds; the result is written so nothing is dropped.
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint CHAINS = 4;  // 1..8 vec4 chains
layout(std430, binding = 0) writeonly buffer O { vec4 o[]; };
layout(push_constant) uniform P { uint iters; float b; float c; } p;

#define STEP(a) a = a * b + c
#define STEPS(a) STEP(a); STEP(a); STEP(a); STEP(a); STEP(a); STEP(a); STEP(a); STEP(a)

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const vec4 b = vec4(p.b), c = vec4(p.c);
  vec4 a0 = vec4(float(i & 1023u) * 1e-4), a1 = a0 + 0.1, a2 = a0 + 0.2, a3 = a0 + 0.3;
  vec4 a4 = a0 + 0.4, a5 = a0 + 0.5, a6 = a0 + 0.6, a7 = a0 + 0.7;
  for (uint k = 0u; k < p.iters; ++k) {
    STEPS(a0);
    if (CHAINS > 1u) { STEPS(a1); }
    if (CHAINS > 2u) { STEPS(a2); }
    if (CHAINS > 3u) { STEPS(a3); }
    if (CHAINS > 4u) { STEPS(a4); }
    if (CHAINS > 5u) { STEPS(a5); }
    if (CHAINS > 6u) { STEPS(a6); }
    if (CHAINS > 7u) { STEPS(a7); }
  }
  o[i] = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7));
}
