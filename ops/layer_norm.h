#pragma once
// LayerNorm over the channels of {N, C} tokens: y = (x − mean)/sqrt(var + eps)·γ + β with the
// biased variance and fp32 statistics, in one dispatch. Two kernels:
//  - RowPerLane: one invocation per token (lavapipe: per-lane texel reads, γ/β in shared memory
//    at constant offsets, vec4 stores).
//  - Cooperative: a group of invocations per token with a shared-memory reduction (real GPUs:
//    coalesced reads, enough parallelism for few long rows).
// Auto picks RowPerLane on CPU drivers, Cooperative elsewhere; both are tested everywhere.
// Under the fast-start kernel preference, RowPerLane with C % 4 == 0 takes C as a push constant
// (one pipeline for every width, rolled passes) instead of a specialisation.
#include <vector>

#include "engine/context.h"
#include "engine/kernel_preference.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class LayerNorm {
 public:
  enum class Variant : uint32_t { Auto = 0, RowPerLane = 1, Cooperative = 2 };
  struct Params {
    int64_t N = 0, C = 0;  // C in [1, 4096]
    float eps = 1e-5f;
    Variant variant = Variant::Auto;
  };

  LayerNorm(Context& ctx, const Params& params);
  // With the kernel family given instead of the context's preference (tests, benchmarks).
  LayerNorm(Context& ctx, const Params& params, KernelPreference kernels);
  // x: {N, C} (or any shape of N·C floats); gamma, beta: [C]; y: N·C floats. x and y must not overlap.
  void record(Recording& rec, const Tensor& x, const Tensor& gamma, const Tensor& beta, const Tensor& y,
              const std::string& stage = "") const;

  // mean, variance, normalise, affine: about 8 flops per element.
  uint64_t flops() const { return 8ull * params_.N * params_.C; }
  const Params& params() const { return params_; }
  Variant variant() const { return variant_; }  // the one Auto resolved to
  // RowPerLane with C % 4 == 0 whose x exceeds maxTexelBufferElements: x through a storage buffer.
  bool storage_reads() const { return storage_reads_; }
  // RowPerLane with C as a push constant (fast start).
  bool pushed_sizes() const { return pushed_; }

  // CPU reference, double statistics.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& gamma,
                        const std::vector<float>& beta, std::vector<float>& y);

 private:
  Params params_;
  Variant variant_;
  bool texel_ = false;      // RowPerLane reads x as vec4s (C % 4 == 0)
  bool storage_reads_ = false;
  bool pushed_ = false;
  uint32_t rows_per_wg_ = 1;  // Cooperative
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
