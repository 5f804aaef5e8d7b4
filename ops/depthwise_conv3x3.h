#pragma once
// LeFF's depthwise 3×3 convolution on a token-major {H, W, C} map: padding circular in W (column
// −1 is column W−1, column W is column 0) and zero in H, then bias and an activation (GELU in
// LeFF). Weight in PyTorch layout [C, 1, 3, 3], used as given. C % 4 == 0 (LeFF's hidden width is
// 4·dim); other shapes go through Conv2d with groups = C. Fast-run specialises the kernel on the
// map size; fast-start passes it as push constants (one pipeline for every layer).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class DepthwiseConv3x3 {
 public:
  struct Params {
    int64_t H = 0, W = 0, C = 0;
    Activation act = Activation::Gelu;
    bool bias = true;
  };

  DepthwiseConv3x3(Context& ctx, const Params& params);
  // With the kernel family given instead of the context's preference (tests, benchmarks).
  DepthwiseConv3x3(Context& ctx, const Params& params, KernelPreference kernels);
  // x, y: H·W·C floats ({H, W, C}); w: [C, 1, 3, 3] (or any shape of 9·C floats); bias: [C].
  // x and y must not overlap.
  void record(Recording& rec, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y,
              const std::string& stage = "") const;

  uint64_t flops() const { return 18ull * params_.H * params_.W * params_.C; }
  const Params& params() const { return params_; }
  // x exceeds maxTexelBufferElements: x, w and bias are read through storage buffers instead.
  bool storage_reads() const { return storage_reads_; }
  // The map size is a push constant (fast start), not specialised.
  bool sizes_pushed() const { return push_sizes_; }

  // CPU reference, double accumulation.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& w,
                        const std::vector<float>* bias, std::vector<float>& y);

 private:
  Params params_;
  uint32_t rows_per_lane_ = 1;
  bool storage_reads_ = false;
  bool push_sizes_ = false;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
