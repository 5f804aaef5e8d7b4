#version 450
#extension GL_GOOGLE_include_directive : require
// Second half of ConvTranspose2d k2 s2: the GEMM result T[m, q·COUT + o] (m = i·W + j pixel,
// q = a·2 + c kernel tap) goes to its output pixel, out[(2i+a)·2W + 2j + c, c_off + o], with
// bias and activation. Invocations run in output order so neighbours store neighbouring
// channels. VEC4 (COUT, LDC, c_off multiples of 4): 4 channels per invocation through vec4
// loads and stores, which lavapipe executes at ~2× the rate of scalar per-lane accesses.
#include "activation.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint COUT = 1;
layout(constant_id = 1) const uint WIN = 1;   // input width
layout(constant_id = 2) const uint LDC = 1;   // output row stride (floats)
layout(constant_id = 3) const uint HAS_BIAS = 0;
layout(constant_id = 4) const uint ACT = 0;
layout(constant_id = 5) const uint VEC4 = 0;
const uint V = VEC4 != 0u ? 4u : 1u;  // channels per invocation
const uint CG = COUT / V;             // channel groups per output pixel

layout(std430, binding = 0) readonly buffer T_ { float T[]; };
layout(std430, binding = 0) readonly buffer T4_ { vec4 T4[]; };
layout(std430, binding = 1) readonly buffer B_ { float bias[]; };
layout(std430, binding = 1) readonly buffer B4_ { vec4 bias4[]; };
layout(std430, binding = 2) writeonly buffer Y_ { float Y[]; };
layout(std430, binding = 2) writeonly buffer Y4_ { vec4 Y4[]; };
layout(push_constant) uniform P { uint groups; uint c_off; } p;  // groups = 4·H·W·CG

vec4 act4(vec4 v) {
  return vec4(pagc_act(v.x, ACT), pagc_act(v.y, ACT), pagc_act(v.z, ACT), pagc_act(v.w, ACT));
}

void main() {
  const uint idx = (gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y) * 64u + gl_LocalInvocationID.x;
  if (idx >= p.groups) return;
  const uint orow = idx / CG, g = idx - orow * CG;  // output pixel (2W per output row), channel group
  const uint y = orow / (2u * WIN), x = orow - y * (2u * WIN);
  const uint m = (y >> 1) * WIN + (x >> 1), q = (y & 1u) * 2u + (x & 1u);
  const uint src = (m * 4u + q) * CG + g;  // in units of V floats
  const uint dst = orow * (LDC / V) + p.c_off / V + g;
  if (VEC4 != 0u) {
    vec4 v = T4[src];
    if (HAS_BIAS != 0u) v += bias4[g];
    Y4[dst] = act4(v);
  } else {
    float v = T[src];
    if (HAS_BIAS != 0u) v += bias[g];
    Y[dst] = pagc_act(v, ACT);
  }
}
