#pragma once
// Conv1d over a token-major sequence {L, Cin} → {L, Cout}, kernel 1 or 3 (3: circular padding
// of 1, as HoHoNet's wrap_lr_pad makes of every padded Conv1d), optional bias, fused activation.
// Built from ops::Gemm so it runs the device's fast GEMM:
//   k = 1: one Gemm (the weight [Cout, Cin, 1] is already Gemm's [out, in]).
//   k = 3: out = Σ_t W_t·x[(l + t − 1) mod L] as three Gemms over row-shifted views of the
//          circularly padded input P {L + 2, ld}, accumulated through Gemm's in-place residual
//          (bias in the first); an activation is a final in-place Elementwise pass (Gemm applies
//          its activation before the residual). P's row stride ld is Cin rounded up to the
//          device's binding alignment so every shifted view is a legal binding. P is either
//          built by the op (one PanoUpsampleW s = 1, halo = 1 copy into a caller scratch) or
//          provided by the producer (input_halo: e.g. PanoUpsampleW with halo = 1, ldc = ld).
// Weights: PyTorch [Cout, Cin, k]; pack_weight() makes k tap matrices [Cout, Cin], each at an
// aligned offset (tap_stride() floats apart).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/elementwise.h"
#include "ops/gemm.h"
#include "ops/op_util.h"
#include "ops/pano_upsample_w.h"

namespace pagc::ops {

class Conv1d {
 public:
  struct Params {
    int64_t L = 0, Cin = 0, Cout = 0;
    int64_t k = 1;  // 1 or 3
    bool bias = false;
    Activation act = Activation::None;
    int64_t ldc = 0, c_offset = 0;  // output row stride (0 = Cout) and channel slice
    // x is already the padded layout {L + 2, padded_ld()} with rows 0 and L + 1 holding the
    // circular halo (x[L − 1] and x[0]) and the sequence in rows 1..L.
    bool input_halo = false;
  };

  Conv1d(Context& ctx, const Params& params);
  // x: {L, Cin}, or the padded layout with input_halo; w_packed: packed_weight_floats() floats
  // from pack_weight(); bias: [Cout] (if params.bias); scratch: ≥ scratch_floats() (only k = 3
  // without input_halo, else may be null); out: ≥ L·ldc floats, channels outside the slice kept.
  void record(Recording& rec, const Tensor& x, const Tensor& w_packed, const Tensor* bias, const Tensor* scratch,
              const Tensor& out, const std::string& stage = "") const;

  int64_t padded_ld() const { return ld_; }
  int64_t padded_floats() const { return (params_.L + 2) * ld_; }
  int64_t scratch_floats() const { return params_.k == 3 && !params_.input_halo ? padded_floats() : 0; }
  int64_t tap_stride() const { return tap_stride_; }
  int64_t packed_weight_floats() const { return params_.k * tap_stride_; }
  uint64_t flops() const { return 2ull * params_.L * params_.Cout * params_.Cin * params_.k; }
  const Params& params() const { return params_; }

  // PyTorch [Cout, Cin, k] → k aligned tap matrices [Cout, Cin] (zeros between them).
  std::vector<float> pack_weight(const std::vector<float>& w_torch) const;

  // CPU reference on the unpadded input {L, Cin} and the PyTorch weight (double accumulation).
  // `out` is resized to L·ldc if smaller; channels outside the slice are left as they are.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& w_torch,
                        const std::vector<float>* bias, std::vector<float>& out);

 private:
  Params params_;
  int64_t ld_ = 0, tap_stride_ = 0;
  std::vector<Gemm> taps_;             // k = 1: one; k = 3: taps 0, 1, 2
  std::vector<PanoUpsampleW> pad_;     // k = 3 without input_halo: the circular pad copy
  std::vector<Elementwise> act_;       // k = 3 with an activation
};

}  // namespace pagc::ops
