#pragma once
// Nearest-neighbour ×2 upsampling on token-major maps: x {H, W, C} → out {2H, 2W, C}, each pixel
// repeated over a 2×2 block (PyTorch F.interpolate(scale_factor=2, mode="nearest")). The output
// may be a channel slice [c_offset, c_offset + C) of rows ldc floats wide. Pure data movement:
// with C, ldc and c_offset multiples of 4 it moves vec4s (twice the rate on lavapipe).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class UpsampleNearest2x {
 public:
  struct Params {
    int64_t H = 0, W = 0, C = 0;
    int64_t ldc = 0, c_offset = 0;  // ldc 0 = C
  };

  UpsampleNearest2x(Context& ctx, const Params& params);
  // x: {H, W, C}; out: ≥ 4·H·W·ldc floats ({2H, 2W, ldc}); channels outside the slice are untouched.
  void record(Recording& rec, const Tensor& x, const Tensor& out, const std::string& stage = "") const;

  const Params& params() const { return params_; }
  bool vec4() const { return vec4_; }

  static void reference(const Params& params, const std::vector<float>& x, std::vector<float>& out);

 private:
  Params params_;
  bool vec4_ = false;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
