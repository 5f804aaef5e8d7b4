#version 450
// Fused PanoFormer sampling attention (ops/pano_sampling_attention.h has the contract): one
// invocation per (query pixel, head, chunk of CK channels), head fastest so neighbouring lanes
// read neighbouring offsets/logits and neighbouring value channels. The value map is read through
// an RGBA32F texel buffer (lavapipe's fast gather path), one vec4 per tap per 4 channels.
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint H = 1;
layout(constant_id = 1) const uint W = 1;
layout(constant_id = 2) const uint M = 1;   // heads
layout(constant_id = 3) const uint CH = 4;  // channels per head
layout(constant_id = 4) const uint CK = 4;  // channels per invocation (divides CH, multiple of 4)
layout(constant_id = 5) const uint V_LD = 4;  // value row stride, floats
layout(constant_id = 6) const uint V_OFF = 0;
layout(constant_id = 7) const uint OFF_LD = 18;
layout(constant_id = 8) const uint OFF_COL = 0;
layout(constant_id = 9) const uint LOG_LD = 9;
layout(constant_id = 10) const uint LOG_COL = 0;
layout(constant_id = 11) const uint OUT_LD = 4;
layout(constant_id = 12) const uint OUT_OFF = 0;
layout(constant_id = 13) const float SY = 1.0;  // float(H / max(H−1, 1))
layout(constant_id = 14) const float SX = 1.0;
const uint NV = CK / 4;      // vec4 accumulators
const uint NCHUNK = CH / CK;

layout(binding = 0) uniform samplerBuffer V;
layout(std430, binding = 1) readonly buffer Off_ { float off[]; };
layout(std430, binding = 2) readonly buffer Log_ { float logit[]; };
layout(std430, binding = 3) readonly buffer Ref_ { vec2 ref[]; };
layout(std430, binding = 4) writeonly buffer Out_ { vec4 out4[]; };

void main() {
  const uint gid = (gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y) * gl_WorkGroupSize.x +
                   gl_LocalInvocationID.x;
  const uint chunk = gid % NCHUNK;
  const uint m = (gid / NCHUNK) % M;
  const uint q = gid / (NCHUNK * M);
  if (q >= H * W) return;

  // Softmax over the head's 9 logits in fp32, max-subtracted (logits of ±1e30 stay finite).
  const uint lb = q * LOG_LD + LOG_COL + m * 9u;
  float e[9];
  float mx = logit[lb];
  for (uint k = 1; k < 9; ++k) mx = max(mx, logit[lb + k]);
  float sum = 0.0;
  for (uint k = 0; k < 9; ++k) {
    e[k] = exp(logit[lb + k] - mx);
    sum += e[k];
  }
  const float inv = 1.0 / sum;

  const uint ob = q * OFF_LD + OFF_COL + m * 18u;
  // Texel index of channel (m·CH + chunk·CK) of pixel 0; a pixel is V_LD/4 texels.
  const int tbase = int((V_OFF + m * CH + chunk * CK) / 4u);
  const int tpix = int(V_LD / 4u);
  vec4 acc[NV];
  for (uint j = 0; j < NV; ++j) acc[j] = vec4(0.0);

  for (uint k = 0; k < 9; ++k) {
    const vec2 r = ref[q * 9u + k];
    precise float py = r.x + off[ob + 2u * k];
    precise float px = r.y + off[ob + 2u * k + 1u];
    precise float ys = py * SY - 0.5;
    precise float xs = px * SX - 0.5;
    const float y0f = floor(ys), x0f = floor(xs);
    precise float fy = ys - y0f;
    precise float fx = xs - x0f;
    const float a = e[k] * inv;
    precise float ay1 = a * fy;
    precise float ay0 = a * (1.0 - fy);
    precise float w00 = ay0 * (1.0 - fx);
    precise float w01 = ay0 * fx;
    precise float w10 = ay1 * (1.0 - fx);
    precise float w11 = ay1 * fx;
    // Zero padding per tap; comparisons are false for NaN, so a NaN position contributes 0.
    const bool vy0 = y0f >= 0.0 && y0f <= float(H - 1u);
    const bool vy1 = y0f >= -1.0 && y0f <= float(H) - 2.0;
    const bool vx0 = x0f >= 0.0 && x0f <= float(W - 1u);
    const bool vx1 = x0f >= -1.0 && x0f <= float(W) - 2.0;
    w00 = (vy0 && vx0) ? w00 : 0.0;
    w01 = (vy0 && vx1) ? w01 : 0.0;
    w10 = (vy1 && vx0) ? w10 : 0.0;
    w11 = (vy1 && vx1) ? w11 : 0.0;
    // Clamped indices keep every fetch inside the map; a clamped tap has weight 0.
    const int yi0 = clamp(int(clamp(y0f, -1.0, float(H))), 0, int(H) - 1);
    const int yi1 = clamp(int(clamp(y0f, -1.0, float(H))) + 1, 0, int(H) - 1);
    const int xi0 = clamp(int(clamp(x0f, -1.0, float(W))), 0, int(W) - 1);
    const int xi1 = clamp(int(clamp(x0f, -1.0, float(W))) + 1, 0, int(W) - 1);
    const int t00 = (yi0 * int(W) + xi0) * tpix + tbase;
    const int t01 = (yi0 * int(W) + xi1) * tpix + tbase;
    const int t10 = (yi1 * int(W) + xi0) * tpix + tbase;
    const int t11 = (yi1 * int(W) + xi1) * tpix + tbase;
    for (uint j = 0; j < NV; ++j) {
      acc[j] += w00 * texelFetch(V, t00 + int(j)) + w01 * texelFetch(V, t01 + int(j)) +
                w10 * texelFetch(V, t10 + int(j)) + w11 * texelFetch(V, t11 + int(j));
    }
  }
  const uint o4 = (q * OUT_LD + OUT_OFF + m * CH + chunk * CK) / 4u;
  for (uint j = 0; j < NV; ++j) out4[o4 + j] = acc[j];
}
