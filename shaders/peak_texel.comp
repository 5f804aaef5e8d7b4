#version 450
// Device peak: RGBA32F uniform texel-buffer fetch rate (the read path of the
// conv/GEMM kernels on lavapipe). Invocation i of T reads PER vec4s, 8 per trip of a
// short rolled loop into two sums (no single dependent add chain), and writes one vec4. CHUNKED 0:
// i, i + T, ... (neighbouring invocations read neighbouring vec4s, a GPU's coalesced pattern);
// 1: a contiguous run of PER vec4s per invocation (what suits a CPU lane). The best one counts.
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint CHUNKED = 0;
layout(binding = 0) uniform samplerBuffer s;
layout(std430, binding = 1) writeonly buffer O { vec4 o[]; };
layout(push_constant) uniform P { uint per; } p;  // a multiple of 8

void main() {
  const uint t = gl_NumWorkGroups.x * 64u, i = gl_GlobalInvocationID.x;
  const uint step = CHUNKED == 1u ? 1u : t;
  vec4 acc0 = vec4(0), acc1 = vec4(0);
  for (uint k = 0u; k < p.per; k += 8u) {
    const uint j = CHUNKED == 1u ? i * p.per + k : i + k * t;
    acc0 += texelFetch(s, int(j));
    acc1 += texelFetch(s, int(j + step));
    acc0 += texelFetch(s, int(j + 2u * step));
    acc1 += texelFetch(s, int(j + 3u * step));
    acc0 += texelFetch(s, int(j + 4u * step));
    acc1 += texelFetch(s, int(j + 5u * step));
    acc0 += texelFetch(s, int(j + 6u * step));
    acc1 += texelFetch(s, int(j + 7u * step));
  }
  o[i] = acc0 + acc1;
}
