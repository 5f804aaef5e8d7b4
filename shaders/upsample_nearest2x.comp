#version 450
// Nearest-neighbour ×2 upsampling (PanoFormer OutputProj, the Segmenters): every input pixel
// of {H, W, C} is repeated over a 2×2 block of {2H, 2W, ·}, written into channels
// [c_off, c_off + C) of rows LDC floats wide. One invocation per input value (VEC4: per 4
// channels, C/LDC/c_off multiples of 4): one load, four stores.
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint C = 1;
layout(constant_id = 1) const uint WIN = 1;
layout(constant_id = 2) const uint LDC = 1;
layout(constant_id = 3) const uint VEC4 = 0;
const uint V = VEC4 != 0u ? 4u : 1u;
const uint CG = C / V;        // channel groups per pixel
const uint LDV = LDC / V;     // output row stride in V-float units

layout(std430, binding = 0) readonly buffer X_ { float X[]; };
layout(std430, binding = 0) readonly buffer X4_ { vec4 X4[]; };
layout(std430, binding = 1) writeonly buffer Y_ { float Y[]; };
layout(std430, binding = 1) writeonly buffer Y4_ { vec4 Y4[]; };
layout(push_constant) uniform P { uint groups; uint c_off; } p;  // groups = H·W·CG

void main() {
  const uint idx = (gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y) * 64u + gl_LocalInvocationID.x;
  if (idx >= p.groups) return;
  const uint pix = idx / CG, g = idx - pix * CG;
  const uint i = pix / WIN, j = pix - i * WIN;
  const uint top = ((2u * i) * (2u * WIN) + 2u * j) * LDV + p.c_off / V + g;  // output (2i, 2j)
  const uint below = 2u * WIN * LDV;                                          // one output row down
  if (VEC4 != 0u) {
    const vec4 v = X4[idx];
    Y4[top] = v;
    Y4[top + LDV] = v;
    Y4[top + below] = v;
    Y4[top + below + LDV] = v;
  } else {
    const float v = X[idx];
    Y[top] = v;
    Y[top + LDV] = v;
    Y[top + below] = v;
    Y[top + below + LDV] = v;
  }
}
