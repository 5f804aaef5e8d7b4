#pragma once
// Linear layer / GEMM: C = act(A·Wᵀ + bias) + residual, fp32, W in PyTorch [out, in] layout.
// A may be a column slice of a wider row (lda, a_offset: the q/offset/attention projections read
// slices), and C may be written into a column slice of a wider row (ldc, c_offset: concatenation
// by writing into channel offsets).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class Gemm {
 public:
  struct Params {
    int64_t M = 0, N = 0, K = 0;
    int64_t lda = 0, a_offset = 0;  // lda 0 = K
    int64_t ldc = 0, c_offset = 0;  // ldc 0 = N
    int64_t ldr = 0, r_offset = 0;  // residual row stride (0 = ldc) and column offset
    Activation act = Activation::None;
    bool bias = true;
    bool residual = false;  // adds R after the activation
  };

  Gemm(Context& ctx, const Params& params);
  // a: ≥ M·lda floats; w: [N, K]; bias: [N] (if params.bias); residual: ≥ M·ldr (if params.residual);
  // c: ≥ M·ldc. The residual may be the same memory as c (in-place x += f(x)).
  void record(Recording& rec, const Tensor& a, const Tensor& w, const Tensor* bias,
              const Tensor* residual, const Tensor& c, const std::string& stage = "") const;

  uint64_t flops() const { return 2ull * params_.M * params_.N * params_.K; }
  const Params& params() const { return params_; }

  // CPU reference (Eigen, fp32 inputs, double accumulation).
  static void reference(const Params& params, const std::vector<float>& a, const std::vector<float>& w,
                        const std::vector<float>* bias, const std::vector<float>* residual,
                        std::vector<float>& c);

 private:
  Params params_;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
