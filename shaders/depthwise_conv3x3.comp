#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Depthwise 3×3 conv, W circular / H zero padding, + bias, + activation, on {H, W, C} (C % 4 == 0).
// One invocation computes RB vertically adjacent pixels of one column for the CB channels of
// its workgroup (gl_WorkGroupID.z), so each input texel it loads serves up to 3 output rows:
// (RB + 2)·3 texel fetches per RB·9 vec4 multiply-adds. The block's 9·CB weights sit in shared
// memory and, with every loop unrolled, are read at constant offsets (broadcasts on lavapipe).
#include "activation.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint H = 1;
layout(constant_id = 1) const uint W = 1;
layout(constant_id = 2) const uint C = 4;
layout(constant_id = 3) const uint ACT = 0;
layout(constant_id = 4) const uint HAS_BIAS = 0;
layout(constant_id = 5) const uint RB = 1;  // output rows per invocation
layout(constant_id = 6) const uint CB = 4;  // channels per workgroup, divides C, multiple of 4
const uint C4 = C / 4u;
const uint CB4 = CB / 4u;
const uint STRIPS = (H + RB - 1u) / RB;

layout(binding = 0) uniform samplerBuffer X;
layout(std430, binding = 1) readonly buffer W_ { float wt[]; };  // [C][3][3]
layout(std430, binding = 2) readonly buffer B_ { float bias[]; };
layout(std430, binding = 3) writeonly buffer Y_ { vec4 Y[]; };

shared vec4 ws[9u * CB4];  // ws[tap·CB4 + j]: channels c0 + 4j … c0 + 4j + 3 of tap (ky·3 + kx)
shared vec4 bs[CB4];

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint c0 = gl_WorkGroupID.z * CB;
  for (uint i = lid; i < 9u * CB4; i += 64u) {
    const uint tap = i / CB4, c = c0 + (i % CB4) * 4u;
    ws[i] = vec4(wt[c * 9u + tap], wt[c * 9u + 9u + tap], wt[c * 9u + 18u + tap], wt[c * 9u + 27u + tap]);
  }
  for (uint i = lid; i < CB4; i += 64u)
    bs[i] = HAS_BIAS != 0u ? vec4(bias[c0 + 4u * i], bias[c0 + 4u * i + 1u], bias[c0 + 4u * i + 2u],
                                  bias[c0 + 4u * i + 3u])
                           : vec4(0.0);
  barrier();

  // Idle invocations of the last workgroup compute a duplicate and store nothing: an early return
  // would put the rest under an execution mask, where lavapipe loads shared memory per lane.
  const uint g0 = gl_GlobalInvocationID.x + gl_NumWorkGroups.x * 64u * gl_WorkGroupID.y;
  const bool live = g0 < W * STRIPS;
  const uint g = min(g0, W * STRIPS - 1u);
  const uint x = g % W, y0 = (g / W) * RB;
  const uint cols[3] = uint[3](x == 0u ? W - 1u : x - 1u, x, x == W - 1u ? 0u : x + 1u);

  vec4 acc[RB * CB4];
  [[unroll]] for (uint r = 0u; r < RB; ++r)
    [[unroll]] for (uint j = 0u; j < CB4; ++j) acc[r * CB4 + j] = bs[j];

  // Input rows y0 − 1 … y0 + RB; rows outside [0, H) are the zero padding (clamped load, then
  // a select: no branch).
  [[unroll]] for (uint rr = 0u; rr < RB + 2u; ++rr) {
    const int iy = int(y0 + rr) - 1;
    const bvec4 valid = bvec4(iy >= 0 && iy < int(H));
    const uint row = uint(clamp(iy, 0, int(H) - 1));
    [[unroll]] for (uint kx = 0u; kx < 3u; ++kx) {
      const int base = int((row * W + cols[kx]) * C4 + c0 / 4u);
      [[unroll]] for (uint j = 0u; j < CB4; ++j) {
        const vec4 a = mix(vec4(0.0), texelFetch(X, base + int(j)), valid);
        [[unroll]] for (uint r = 0u; r < RB; ++r) {
          const uint ky = rr - r;  // output row y0 + r uses input row y0 + r − 1 + ky
          if (ky < 3u) acc[r * CB4 + j] += a * ws[(ky * 3u + kx) * CB4 + j];
        }
      }
    }
  }

  [[unroll]] for (uint r = 0u; r < RB; ++r) {
    const uint oy = y0 + r;
    if (!live || oy >= H) break;
    const uint o = (oy * W + x) * C4 + c0 / 4u;
    [[unroll]] for (uint j = 0u; j < CB4; ++j) {
      const vec4 v = acc[r * CB4 + j];
      Y[o + j] = vec4(pagc_act(v.x, ACT), pagc_act(v.y, ACT), pagc_act(v.z, ACT), pagc_act(v.w, ACT));
    }
  }
}
