#pragma once
// PanoFormer's sampling attention core (PSA, docs/spec/PANOFORMER.md §2.4 steps 5–6), fused: per query
// pixel and head, 9 points p_k = ref[h,w,k] + off[(m·9+k)·2 + {0: row, 1: col}], a softmax over the
// 9 logits, bilinear samples of the head's channels of the value map, and their weighted sum.
// The 9 sampled maps are never materialised.
//
// Sampling follows the official grid_sample call exactly (pitfall 1): the sampled continuous pixel
// position is x_s = p_col·W/(W−1) − 0.5, y_s = p_row·H/(H−1) − 0.5 (max(n−1, 1) for n = 1), with
// standard 4-tap bilinear weights and every tap outside [0,H−1]×[0,W−1] contributing 0 (no wrap,
// no clamp; a col of exactly W is outside). fp32 arithmetic on the device, per axis, in this order
// (d = float(n/max(n−1, 1) − 1) = 1/(n−1), 0 for n = 1):
//   I = floor(ref) + floor(off)  (exact);   F = (ref − floor(ref)) + (off − floor(off));
//   R = (I·d + F·d) + (F − 0.5);   y0 = I + floor(R);   fy = R − floor(R)
// which is y_s = (ref + off)·n/(n−1) − 0.5 without rounding p = ref + off to fp32 first: ~1e-6 px
// instead of the ~3e-5 px of a plain fp32 evaluation at col ≈ 500 (the official code's fp32 noise).
//   a_k = exp(l_k − max l) · (1 / Σ exp(l − max l));
//   taps (y0,x0) (y0,x1) (y1,x0) (y1,x1) weighted (a_k·(1−fy))·(1−fx), (a_k·(1−fy))·fx, ...
// The position and tap-weight math is `precise` (no contraction), so given a_k it is reproducible
// bit for bit on any device.
//
// Two shaders: pano_sampling_attention_texel (the fast path, chosen when full tensors of the
// offsets, logits and reference points are whole 16-byte texels — every even-sized level) reads
// them through RGBA32F texel buffers too; pano_sampling_attention reads them as SSBO scalars and
// takes any layout. One invocation per (pixel, head, ≤32-channel chunk), 8 vec4 accumulators.
//
// Layouts (fp32, token-major, strides in floats):
//   v       value map (k_proj output): pixel q's channel c at q·v_ld + v_offset + c; bound as an
//           RGBA32F texel buffer, so v_ld, v_offset and C are multiples of 4.
//   offsets q·off_ld + off_offset + (m·9+k)·2 + {0,1}
//   logits  q·logit_ld + logit_offset + m·9 + k
//           offsets and logits may be one tensor: the output of one GEMM with the concatenated
//           [offset_proj; A_proj] weights, {H, W, 27·M} (Params::concatenated()).
//   ref     [H, W, 9, 2] (row, col), ops::reference_points(H, W).
//   out     q·out_ld + out_offset + c (multiples of 4): head m owns channels [m·Ch, (m+1)·Ch).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class PanoSamplingAttention {
 public:
  struct Params {
    int64_t H = 0, W = 0, C = 0, heads = 0;  // C = heads·Ch, Ch a multiple of 4
    int64_t v_ld = 0, v_offset = 0;          // v_ld 0 = C
    int64_t off_ld = 0, off_offset = 0;      // off_ld 0 = 18·heads
    int64_t logit_ld = 0, logit_offset = 0;  // logit_ld 0 = 9·heads
    int64_t out_ld = 0, out_offset = 0;      // out_ld 0 = C
    bool generic_path = false;  // force the SSBO-scalar shader even where the texel path applies (tests)

    // Offsets and logits in one {H, W, 27·heads} tensor: 18·heads offsets, then 9·heads logits.
    static Params concatenated(int64_t H, int64_t W, int64_t C, int64_t heads);
  };

  PanoSamplingAttention(Context& ctx, const Params& params);
  // With the kernel family given instead of the context's preference (tests): fast-start passes
  // the map size, strides and offsets as push constants (one pipeline per head layout).
  PanoSamplingAttention(Context& ctx, const Params& params, KernelPreference kernels);
  // `offsets` and `logits` may be the same tensor. `out` must not overlap any input.
  void record(Recording& rec, const Tensor& v, const Tensor& offsets, const Tensor& logits,
              const Tensor& ref, const Tensor& out, const std::string& stage = "") const;

  const Params& params() const { return params_; }
  int64_t head_channels() const { return params_.C / params_.heads; }
  // Channels one invocation accumulates (a divisor of Ch: 32, 16, 8 or 4).
  int64_t channels_per_invocation() const { return chunk_; }
  // Offsets, logits and reference points read through texel buffers (the fast path): chosen when
  // full {H, W, ld} tensors of them are whole 16-byte texels, true for every even-sized level.
  // Then record() wants the offsets/logits tensors to hold their span rounded up to 4 floats
  // (a full {H, W, ld} tensor always does).
  bool texel_path() const { return texel_path_; }
  // A vec4 input exceeds maxTexelBufferElements: every vec4 input is a storage buffer instead
  // (the shader's .storage build).
  bool storage_reads() const { return storage_reads_; }
  bool sizes_pushed() const { return push_sizes_; }
  // H·W·9·C: the unit of the G(sample·channel)/s figure.
  uint64_t sample_channels() const { return 9ull * params_.H * params_.W * params_.C; }

  // CPU reference in double (inputs fp32, same layouts); writes only the output slice.
  static void reference(const Params& params, const std::vector<float>& v, const std::vector<float>& offsets,
                        const std::vector<float>& logits, const std::vector<float>& ref,
                        std::vector<float>& out);

 private:
  Params params_;
  int64_t chunk_ = 4;
  uint64_t texel_alignment_ = 1, max_texels_ = 0;
  bool texel_path_ = false;
  bool storage_reads_ = false;
  bool push_sizes_ = false;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
