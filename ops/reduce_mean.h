#pragma once
// Mean over one axis: x {outer, L, C} → y {outer, C}, y[o, c] = mean_l x[o, l, c], fp32 (Kahan-
// compensated), one dispatch, any sizes. The pose decoder's pooling over the W/4 positions is
// {L, C} → {C} (outer = 1); a mean over channels is {L, C} → {L} (outer = L, L = C, C = 1).
// On CPU drivers L ≤ 1,048,000 (lavapipe caps the loop iterations of an invocation).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class ReduceMean {
 public:
  struct Params {
    int64_t outer = 1, L = 0, C = 0;
  };

  ReduceMean(Context& ctx, const Params& params);
  // x: outer·L·C floats; y: outer·C floats.
  void record(Recording& rec, const Tensor& x, const Tensor& y, const std::string& stage = "") const;

  const Params& params() const { return params_; }

  // CPU reference, double accumulation.
  static void reference(const Params& params, const std::vector<float>& x, std::vector<float>& y);

 private:
  Params params_;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
