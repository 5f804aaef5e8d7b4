#pragma once
// 1-D multi-head self-attention over a sequence {L, d} (PyTorch nn.MultiheadAttention as HoHoNet's
// TransEn uses it: packed in_proj [3d, d] in q, k, v order + in_proj_bias [3d], out_proj):
//   q, k, v = x·W{q,k,v}ᵀ + b;  per head h (width hd = d/heads):
//   O_h = softmax(q_h·k_hᵀ / √hd)·v_h;  out = O·W_oᵀ + b_o (+ residual).
// Everything heavy runs through ops::Gemm (the device's fast kernel): Q (1 Gemm), K_h (1 per
// head, dense [L, hd] because it is Gemm's "weight" operand for the scores), V_hᵀ = W_v,h·xᵀ
// (1 per head, dense [hd, L] for the same reason), S_h = Q_h·K_hᵀ (1 per head, Q_h read as a
// column slice), one softmax dispatch over all heads (scale folded in, fp32, max-subtracted),
// O_h = P_h·V_h + b_v,h (1 per head, written into O's column slice; b_v moves past the softmax
// because every row of P sums to 1), and out_proj (1 Gemm, optional in-place residual):
// 4·heads + 3 dispatches.
// pack_in_proj() repacks in_proj once at load so every per-head weight and bias block starts at
// the device's binding alignment (any d, heads); scratch holds Q, K_h, V_hᵀ, S_h and O.
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/gemm.h"
#include "ops/op_util.h"

namespace pagc::ops {

class MultiHeadAttention {
 public:
  struct Params {
    int64_t L = 0, d = 0, heads = 8;
    bool residual = false;  // out = residual + MHA(x); residual may be the same memory as out
  };
  struct Weights {
    Tensor in_proj;           // pack_in_proj(in_proj_weight, in_proj_bias): packed_in_proj_floats()
    Tensor out_proj_weight;   // [d, d]
    Tensor out_proj_bias;     // [d]
  };

  MultiHeadAttention(Context& ctx, const Params& params);
  // x: {L, d}; scratch: ≥ scratch_floats(), overlapping nothing else; out: {L, d}, must not
  // overlap x.
  void record(Recording& rec, const Tensor& x, const Weights& w, const Tensor& scratch, const Tensor* residual,
              const Tensor& out, const std::string& stage = "") const;

  std::vector<float> pack_in_proj(const std::vector<float>& in_proj_weight, const std::vector<float>& in_proj_bias) const;
  int64_t packed_in_proj_floats() const { return packed_floats_; }
  int64_t scratch_floats() const { return scratch_floats_; }
  int64_t head_dim() const { return params_.d / params_.heads; }
  uint64_t flops() const;  // matmuls only (projections, scores, weighted sums)
  const Params& params() const { return params_; }

  // CPU reference in double: in_proj [3d, d] + [3d], out_proj [d, d] + [d]; residual optional.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& in_proj_weight,
                        const std::vector<float>& in_proj_bias, const std::vector<float>& out_proj_weight,
                        const std::vector<float>& out_proj_bias, const std::vector<float>* residual,
                        std::vector<float>& out);

 private:
  struct Layout {  // float offsets, each block aligned
    int64_t wq, wk, wv, w_head;  // wk/wv: head h at wk + h·w_head
    int64_t bq, bk, bv, b_head;
  };
  struct ScratchLayout {
    int64_t q, k, vt, s, o, kv_head, s_head;  // k/vt: head h at k + h·kv_head; s: s + h·s_head
  };

  Params params_;
  Layout w_;
  ScratchLayout s_;
  int64_t packed_floats_ = 0, scratch_floats_ = 0;
  std::vector<Gemm> gemms_;  // q, k (per head), vt (per head), scores, pv, out: see record()
  const Pipeline* softmax_;
};

}  // namespace pagc::ops
