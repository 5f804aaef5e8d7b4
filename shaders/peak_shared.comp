#version 450
// Device peak: shared-memory read bandwidth. A workgroup of 128 (the Vulkan minimum) fills a
// 128-vec4 tile, then every invocation reads 8 tile entries per trip (unrolled) at rotating
// offsets, so no read is a loop invariant; 16 bytes per read are counted.
layout(local_size_x = 128) in;
layout(std430, binding = 0) writeonly buffer O { vec4 o[]; };
layout(push_constant) uniform P { uint iters; } p;
shared vec4 tile[128];

void main() {
  const uint l = gl_LocalInvocationID.x;
  tile[l] = vec4(float(l), float(gl_WorkGroupID.x), 1.0, 2.0);
  barrier();
  vec4 acc0 = vec4(0), acc1 = vec4(0);
  for (uint k = 0u; k < p.iters; ++k) {
    const uint base = l + k * 8u;
    acc0 += tile[(base + 1u) & 127u];
    acc1 += tile[(base + 2u) & 127u];
    acc0 += tile[(base + 3u) & 127u];
    acc1 += tile[(base + 4u) & 127u];
    acc0 += tile[(base + 5u) & 127u];
    acc1 += tile[(base + 6u) & 127u];
    acc0 += tile[(base + 7u) & 127u];
    acc1 += tile[(base + 8u) & 127u];
  }
  o[gl_GlobalInvocationID.x] = acc0 + acc1;
}
