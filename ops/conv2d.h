#pragma once
// Conv2d on token-major maps: {H, W, Cin} → {Ho, Wo, Cout}, any kernel / stride / padding, with a
// per-axis padding mode (zero, or circular: wrapped columns as in HoHoNet's wrap_lr_pad and
// PanoFormer's InputProj/Downsample), groups 1 or depthwise (groups = Cin = Cout), optional bias,
// a fused activation, an optional nearest ×k upsampling of the input (Segmenter / OutputProj
// upsample before their conv, never materialised), an input channel slice (ldi/in_offset) and an
// output channel slice (ldc/c_offset: concatenation without a copy pass).
//
// Dense convs run as an implicit GEMM built for lavapipe's costs (docs/spec/LAVAPIPE.md): one
// invocation computes R horizontally adjacent output pixels × NS output channels; the NS
// channels' weights for a chunk of the Cin·kh·kw reduction sit in shared memory and, with the
// whole body unrolled, are read at compile-time-constant offsets (broadcast operands); input
// vec4s come through an RGBA32F texel buffer (Cin % 4 == 0, else scalar SSBO loads), each loaded
// once and reused for every kernel column and output pixel that needs it. A reduction too long
// for one shared tile is split into chunks (kernel rows × input-channel blocks), one dispatch
// each, accumulating in the destination. Outputs go out as vec4 stores (channels, or 4 pixels of
// a single-channel map); other slices fall back to scalar stores, which lavapipe runs several
// times slower. The plan (R, NS, chunking) comes from a cost model of lavapipe and can be forced
// for tests. Real GPUs run the same kernel (correct, not tuned for them).
//
// The fast-start variant (conv2d_rolled.comp, under the fast-start kernel preference): the same
// implicit GEMM with rolled loops over the kernel taps and input-channel blocks, the weights
// handed to every lane by subgroupShuffle, and all sizes as push constants, so layers with the
// same epilogue share one pipeline and no layer pays its own JIT. Needs subgroup shuffle and
// Cin, ldi, in_offset % 4 == 0; one dispatch, no chunks.
#include <vector>

#include "engine/context.h"
#include "engine/kernel_preference.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

enum class Padding : uint32_t { Zero = 0, Circular = 1 };

struct Conv2dPlan {
  enum class Kind : uint32_t { Dense = 0, Depthwise = 1 };
  Kind kind = Kind::Dense;
  bool rolled = false;  // Dense: conv2d_rolled.comp (ns channels per workgroup, K blocks of kb vec4s)
  uint32_t kb = 8;
  bool texel = false;   // Dense: input read as vec4 texels
  bool storage_reads = false;  // Dense: a texel binding exceeds maxTexelBufferElements: the .storage build
  uint32_t wg = 64;     // invocations per workgroup
  uint32_t ns = 1;      // output channels per workgroup (Dense)
  uint32_t r = 1;       // output pixels per invocation (Dense)
  uint32_t kyc = 1;     // kernel rows per chunk (Dense; divides kh)
  uint32_t cc = 1;      // input channels per chunk (Dense; divides Cin)
  uint32_t chunks = 1;  // dispatches: (kh / kyc)·(Cin / cc)
  double est_ms = 0;    // the cost model's estimate (lavapipe-calibrated)
};

class Conv2d {
 public:
  struct Params {
    int64_t H = 0, W = 0, Cin = 0, Cout = 0;  // input map before upsampling
    int64_t kh = 1, kw = 1, sh = 1, sw = 1, ph = 0, pw = 0;
    Padding pad_h = Padding::Zero, pad_w = Padding::Zero;
    int64_t groups = 1;    // 1, or Cin (= Cout): depthwise
    int64_t upsample = 1;  // nearest-neighbour ×upsample of the input before padding
    bool bias = true;
    Activation act = Activation::None;
    int64_t ldi = 0, in_offset = 0;  // input pixel stride in floats (0 = Cin) and channel offset
    int64_t ldc = 0, c_offset = 0;   // output pixel stride (0 = Cout) and channel offset
    // Plan overrides for tests (0 = the cost model's choice): see Conv2dPlan.
    uint32_t force_ns = 0, force_r = 0, force_kyc = 0, force_cc = 0;
    // Dense kernel: Auto follows the context's kernel preference (a forced tiling above means
    // the unrolled kernel); Rolled where the device and shape allow it (else the unrolled
    // kernel); Unrolled never the rolled one.
    enum class Kernel { Auto, Unrolled, Rolled } kernel = Kernel::Auto;
  };

  Conv2d(Context& ctx, const Params& params);
  // The plan the constructor would use on a device with these capabilities (validates params).
  static Conv2dPlan choose_plan(const Params& params, const DeviceCaps& caps,
                                KernelPreference preference = KernelPreference::FastRun);

  int64_t out_h() const { return ho_; }
  int64_t out_w() const { return wo_; }
  const Params& params() const { return params_; }
  const Conv2dPlan& plan() const { return plan_; }
  std::string plan_str() const;

  // Host repacking at load: PyTorch weight [Cout, Cin/groups, kh, kw] → the layout record()
  // reads, of shape packed_weight_shape(). Dense: [chunk][Cout padded to NS][kyc][kw][cc padded
  // to 4], zeros in the padding; rolled: [Cout][kh][kw][Cin]. Depthwise: [kh·kw][C].
  std::vector<float> pack_weights(const std::vector<float>& weight) const;
  std::vector<int64_t> packed_weight_shape() const;

  // x: H·W·ldi floats (channels [in_offset, +Cin) of each pixel are read); w: the tensor holding
  // pack_weights(); bias: [Cout] (if params.bias); y: Ho·Wo·ldc floats (channels
  // [c_offset, +Cout) are written, the others untouched). x and y must not overlap.
  void record(Recording& rec, const Tensor& x, const Tensor& packed_w, const Tensor* bias, const Tensor& y,
              const std::string& stage = "") const;

  uint64_t flops() const;

  // CPU reference on the PyTorch weight layout, double accumulation. y must already hold
  // Ho·Wo·ldc floats (only the slice is written) or is resized to that, zero-filled.
  static void reference(const Params& params, const std::vector<float>& x, const std::vector<float>& weight,
                        const std::vector<float>* bias, std::vector<float>& y);

 private:
  void record_rolled(Recording& rec, const BufferRange& x, const BufferRange& w, const BufferRange& b,
                     const BufferRange& y, const std::string& stage) const;

  Params params_;
  int64_t ho_ = 0, wo_ = 0;
  Conv2dPlan plan_;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
