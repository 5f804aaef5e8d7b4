#version 450
#extension GL_GOOGLE_include_directive : require
#include "read4.glsl"
// Dense Conv2d, input read as RGBA32F texels (Cin, ldi and the channel offset multiples of 4).
READ4_BUFFER(0, X);
vec4 load_x(int pixel, uint c);
#include "conv2d_body.glsl"

vec4 load_x(int pixel, uint c) { return READ4(X, pixel * int(LDI / 4u) + int((p.in_off + c) / 4u)); }
