#version 450
// Device peak: the cost of a near-empty dispatch and of a barrier. One invocation writes one
// word, so the time is the driver's per-dispatch (or per-barrier) overhead.
layout(local_size_x = 1) in;
layout(std430, binding = 0) writeonly buffer O { uint o[]; };
layout(push_constant) uniform P { uint v; } p;

void main() { o[0] = p.v; }
