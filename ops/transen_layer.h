#pragma once
// One pre-norm Transformer encoder layer of HoHoNet's TransEn (mode 'pre', ReLU FFN), in place
// on a sequence x {L, d}:
//   x += MHA(LN1(x));   x += W2·ReLU(W1·LN2(x) + b1) + b2
// Dispatches: LayerNorm, MultiHeadAttention (its out_proj adds into x), LayerNorm, Gemm (+ReLU),
// Gemm (+ residual into x). Dropout is the identity at inference. The positional table
// (ops/sinusoidal_table.h) is added once before the first layer with an Elementwise Add.
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/gemm.h"
#include "ops/layer_norm.h"
#include "ops/multi_head_attention.h"

namespace pagc::ops {

class TransEnLayer {
 public:
  struct Params {
    int64_t L = 0, d = 0, heads = 8, ffn = 2048;
    float eps = 1e-5f;  // nn.LayerNorm default
  };
  // Device weights (PyTorch names in comments).
  struct Weights {
    Tensor norm1_weight, norm1_bias;      // norm1.{weight,bias} [d]
    MultiHeadAttention::Weights attn;     // self_attn: in_proj packed by attention().pack_in_proj
    Tensor norm2_weight, norm2_bias;      // norm2.{weight,bias} [d]
    Tensor linear1_weight, linear1_bias;  // linear1 [ffn, d], [ffn]
    Tensor linear2_weight, linear2_bias;  // linear2 [d, ffn], [d]
  };
  // The same in PyTorch layouts on the host, for the reference.
  struct HostWeights {
    std::vector<float> norm1_weight, norm1_bias, in_proj_weight, in_proj_bias, out_proj_weight, out_proj_bias;
    std::vector<float> norm2_weight, norm2_bias, linear1_weight, linear1_bias, linear2_weight, linear2_bias;
  };

  TransEnLayer(Context& ctx, const Params& params);
  // x: {L, d}, read and updated in place; scratch: ≥ scratch_floats(), overlapping nothing else.
  void record(Recording& rec, const Tensor& x, const Weights& w, const Tensor& scratch,
              const std::string& stage = "") const;

  int64_t scratch_floats() const { return hidden_offset_ + std::max(attn_.scratch_floats(), params_.L * params_.ffn); }
  const MultiHeadAttention& attention() const { return attn_; }
  const Params& params() const { return params_; }

  // CPU reference of the whole layer (double; LayerNorm with biased variance), x in place.
  static void reference(const Params& params, std::vector<float>& x, const HostWeights& w);

 private:
  Params params_;
  LayerNorm norm_;
  MultiHeadAttention attn_;
  Gemm linear1_, linear2_;
  int64_t hidden_offset_ = 0;  // scratch: [LN output | MHA scratch, later the FFN hidden]
};

}  // namespace pagc::ops
