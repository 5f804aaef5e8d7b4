#pragma once
// Strided row copy / add between channel slices: dst[m, d_off + n] = a[m, a_off + n]
// (+ b[m, b_off + n]) for m < rows, n < channels. Used where a tensor must land inside a wider
// concat buffer and no producer can write it there directly, and for debug snapshots of stages.
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class ChannelCopy {
 public:
  struct Slice {
    int64_t ld = 0, offset = 0;  // row stride and first channel, in floats
  };
  struct Params {
    int64_t rows = 0, channels = 0;
    Slice a, b, dst;  // ld 0 = channels
    bool add = false;  // dst = a + b instead of dst = a
  };

  ChannelCopy(Context& ctx, const Params& params);
  // `b` is ignored unless params.add. dst must not overlap a or b unless it is exactly the same
  // slice (in-place add).
  void record(Recording& rec, const Tensor& a, const Tensor* b, const Tensor& dst,
              const std::string& stage = "") const;
  static void reference(const Params& params, const std::vector<float>& a, const std::vector<float>* b,
                        std::vector<float>& dst);

 private:
  Params params_;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
