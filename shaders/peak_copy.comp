#version 450
// Device peak: storage-buffer copy bandwidth (read + write). Invocation i of T copies PER vec4s,
// 8 per trip of a short rolled loop. CHUNKED 0: i, i + T, ... (neighbouring invocations touch
// neighbouring vec4s); 1: a contiguous run of PER vec4s per invocation. The best one counts.
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint CHUNKED = 0;
layout(std430, binding = 0) readonly buffer S { vec4 s[]; };
layout(std430, binding = 1) writeonly buffer D { vec4 d[]; };
layout(push_constant) uniform P { uint per; } p;  // a multiple of 8

void main() {
  const uint t = gl_NumWorkGroups.x * 64u, i = gl_GlobalInvocationID.x;
  const uint step = CHUNKED == 1u ? 1u : t;
  for (uint k = 0u; k < p.per; k += 8u) {
    const uint j = CHUNKED == 1u ? i * p.per + k : i + k * t;
    d[j] = s[j];
    d[j + step] = s[j + step];
    d[j + 2u * step] = s[j + 2u * step];
    d[j + 3u * step] = s[j + 3u * step];
    d[j + 4u * step] = s[j + 4u * step];
    d[j + 5u * step] = s[j + 5u * step];
    d[j + 6u * step] = s[j + 6u * step];
    d[j + 7u * step] = s[j + 7u * step];
  }
}
