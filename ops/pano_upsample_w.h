#pragma once
// HoHoNet's pano_upsample_w (lib/model/utils.py): width upsampling ×s of a panorama feature map
// {H, W, C} (or a sequence {W, C}, H = 1), height untouched: prepend the last column and append
// the first, interpolate linearly (bilinear with scale (1, s) in 4-D), align_corners=False,
// then crop s columns on each side. s = 1 is the identity (bit-exact). Against PyTorch 1.13's
// CPU kernel (checked on random data): power-of-two s have the same indices and weights and the
// blend differs by ≤ 1 ulp (PyTorch contracts it to FMA in its vector loops only); other s
// differ by up to ~1e-6 in the weights (PyTorch's index arithmetic is not plain fp32). With
// exact data the device matches the CPU reference bit for bit.
//
// halo > 0 writes `halo` extra circularly wrapped columns on each side ({H, s·W + 2·halo, C}),
// the padding a following circular Conv1d/Conv2d would otherwise have to copy; with s = 1 that
// makes this op a plain circular pad. Output pixels may be ldc floats apart with the channels
// at c_offset (a channel slice, or the aligned row stride Conv1d wants for its padded input).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class PanoUpsampleW {
 public:
  struct Params {
    int64_t H = 1, W = 0, C = 0;
    int64_t s = 1;
    int64_t halo = 0;  // wrapped columns each side of the output, ≤ s·W
    int64_t ldc = 0, c_offset = 0;  // output pixel stride (0 = C) and channel offset
  };

  PanoUpsampleW(Context& ctx, const Params& params);
  // x: H·W·C floats; out: ≥ H·(s·W + 2·halo)·ldc floats; channels outside the slice untouched.
  void record(Recording& rec, const Tensor& x, const Tensor& out, const std::string& stage = "") const;

  int64_t out_width() const { return params_.s * params_.W + 2 * params_.halo; }
  int64_t out_floats() const { return params_.H * out_width() * params_.ldc; }
  const Params& params() const { return params_; }
  bool vec4() const { return vec4_; }

  // CPU reference: PyTorch's index and weight computation (float scale and λ), the blend in
  // double. `out` is resized to out_floats() if smaller; channels outside the slice are kept.
  static void reference(const Params& params, const std::vector<float>& x, std::vector<float>& out);

 private:
  Params params_;
  bool vec4_ = false;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
