#pragma once
// ConvTranspose2d with kernel 2, stride 2 and no padding (PanoFormer's Upsample) on token-major
// feature maps: x {H, W, Cin} → out {2H, 2W, Cout}, out[2i+a, 2j+c, o] = b[o] + Σ_ci x[i,j,ci]·W[ci,o,a,c].
// The output may be a channel slice [c_offset, c_offset + Cout) of a wider destination row of
// ldc floats: the decoder writes the upsampled half of its concat [upsampled, skip] in place.
//
// Two dispatches: the GEMM T = x·Wpᵀ {H·W, 4·Cout} through ops::Gemm (so it runs whatever kernel
// Gemm picks for the device: on lavapipe the broadcast kernel is ~10× a hand-rolled loop kernel
// that stores scattered rows directly), then a scatter that adds the bias, applies the
// activation and stores every value at its output pixel and channel slice. T lives in a caller
// scratch tensor of scratch_floats(). (Once Gemm can store rows in groups — row m to
// (m / W)·group_stride + (m % W)·ldc — four Gemms with c_offset per tap would write the slice
// directly and the scratch and scatter would go.)
//
// Weights: PyTorch stores [Cin, Cout, 2, 2]. pack_weight() repacks that once at load into
// [4·Cout, Cin] with row (a·2 + c)·Cout + o: four stacked Linear weights in Gemm's [out, in] order.
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/gemm.h"
#include "ops/op_util.h"

namespace pagc::ops {

class ConvTranspose2x2 {
 public:
  struct Params {
    int64_t H = 0, W = 0, Cin = 0, Cout = 0;
    int64_t ldc = 0, c_offset = 0;  // ldc 0 = Cout
    bool bias = true;
    Activation act = Activation::None;
  };

  ConvTranspose2x2(Context& ctx, const Params& params);
  // x: {H, W, Cin}; w_packed: [4·Cout, Cin] from pack_weight(); bias: [Cout] (if params.bias);
  // scratch: ≥ scratch_floats(), must not overlap the others; out: ≥ 4·H·W·ldc floats, i.e.
  // {2H, 2W, ldc}. Channels outside the slice are not touched.
  void record(Recording& rec, const Tensor& x, const Tensor& w_packed, const Tensor* bias, const Tensor& scratch,
              const Tensor& out, const std::string& stage = "") const;

  int64_t scratch_floats() const { return 4 * params_.H * params_.W * params_.Cout; }
  uint64_t flops() const { return 8ull * params_.H * params_.W * params_.Cout * params_.Cin; }
  const Params& params() const { return params_; }
  const Gemm& gemm() const { return gemm_; }
  bool vec4_scatter() const { return vec4_; }

  // PyTorch [Cin, Cout, 2, 2] → [4·Cout, Cin].
  static std::vector<float> pack_weight(const std::vector<float>& w_torch, int64_t cin, int64_t cout);

  // CPU reference on the PyTorch weight layout [Cin, Cout, 2, 2] (double accumulation). `out`
  // is resized to 4·H·W·ldc if smaller; channels outside the slice are left as they are.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& w_torch,
                        const std::vector<float>* bias, std::vector<float>& out);

 private:
  Params params_;
  Gemm gemm_;
  const Pipeline* scatter_;
  bool vec4_ = false;  // scatter moves 4 channels per invocation
};

}  // namespace pagc::ops
