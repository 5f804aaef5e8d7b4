#pragma once
// Linear layer / GEMM: C = act(A·Wᵀ + bias) + residual, fp32, W in PyTorch [out, in] layout.
// A may be a column slice of a wider row (lda, a_offset: the q/offset/attention projections read
// slices), and C may be written into a column slice of a wider row (ldc, c_offset: concatenation
// by writing into channel offsets).
//
// The kernel is chosen per device and shape when the op is built (ops/gemm_plan.h): a fully
// unrolled shared-broadcast kernel on CPU drivers, a shared-memory tiled kernel on GPUs, and the
// generic kernel for whatever those cannot take; a rolled, fast-compiling CPU-driver kernel on
// request. $PAGC_GEMM=generic|fast|broadcast|rolled|tiled forces one.
#include <string>
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/gemm_plan.h"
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
  // Asks for a kernel variant (benchmarks, tests); a shape it cannot take runs generic.
  Gemm(Context& ctx, const Params& params, GemmVariant variant);
  // a: ≥ M·lda floats; w: [N, K]; bias: [N] (if params.bias); residual: ≥ M·ldr (if params.residual);
  // c: ≥ M·ldc. The residual may be the same memory as c (in-place x += f(x)).
  void record(Recording& rec, const Tensor& a, const Tensor& w, const Tensor* bias,
              const Tensor* residual, const Tensor& c, const std::string& stage = "") const;

  uint64_t flops() const { return 2ull * params_.M * params_.N * params_.K; }
  const Params& params() const { return params_; }
  // The kernel that runs (Generic, Broadcast, Rolled or Tiled) and its tile sizes.
  GemmVariant variant() const { return plan_.variant; }
  const GemmPlan& plan() const { return plan_; }

  // CPU reference (Eigen, fp32 inputs, double accumulation).
  static void reference(const Params& params, const std::vector<float>& a, const std::vector<float>& w,
                        const std::vector<float>* bias, const std::vector<float>* residual,
                        std::vector<float>& c);

 private:
  void record_broadcast(Recording& rec, const Tensor& a, const Tensor& w, const Tensor* bias,
                        const Tensor* residual, const Tensor& c, const std::string& stage) const;
  void record_rolled(Recording& rec, const Tensor& a, const Tensor& w, const Tensor* bias,
                     const Tensor* residual, const Tensor& c, const std::string& stage) const;
  void record_simple(Recording& rec, const Pipeline& pipeline, uint32_t tile_m, uint32_t tile_n,
                     const Tensor& a, const Tensor& w, const Tensor* bias, const Tensor* residual,
                     const Tensor& c, const std::string& stage) const;

  Context* ctx_;
  Params params_;
  GemmPlan plan_;
  const Pipeline* pipeline_ = nullptr;       // the plan's kernel (broadcast: the full slices)
  const Pipeline* tail_pipeline_ = nullptr;  // broadcast: the last N % NS columns
  PipelineDesc generic_desc_;                // record-time fallback (misaligned texel views)
};

}  // namespace pagc::ops
