#pragma once
// Per pixel, in one dispatch: background depth D_b (the prism min-form, docs/spec/GEOMETRY.md §3.4), its
// validity (§3.6), the fusion weight w = w_max·σ(z_bg)·[z_ir ≤ 0]·valid (§5.1) and the fused depth
// D_f = w·D_b + (1 − w)·D_p, from D_p, the logits, the row table and the room scalars buffer that
// RoomLayoutReduce wrote (h_c, ρ(x), per-column h_u). Steps (8)–(10) of
// panorama/geometry/background_depth_ref.h. Where D_b is invalid: w = 0, D_b = D_p, D_f = D_p.
#include <optional>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"
#include "ops/room_scalars.h"

namespace pagc::ops {

class BackgroundFusion {
 public:
  struct Params {
    int64_t H = 0, W = 0;    // W % 4 == 0 (four pixels of a row per invocation)
    float depth_max = 20.0f;  // D_B_MAX, metres
    float w_max = 1.0f;       // RGCNet's tester effectively uses 0.5
  };
  struct Inputs {
    Tensor depth;                      // D_p, H·W
    std::optional<Tensor> z_bg, z_ir;  // H·W; absent: σ = 1 / nothing irregular
    Tensor rows;                       // room_scalars row table, H×4
    Tensor scalars;                    // room_scalars::floats(W)
  };
  struct Outputs {
    Tensor background_depth, weight, fused_depth, valid;  // H·W each; valid is 0/1
  };

  BackgroundFusion(Context& ctx, const Params& params);
  // Inputs are read as vec4s (16-byte aligned offsets, as the arenas give): texel buffers where
  // H·W fits maxTexelBufferElements·4, else storage buffers.
  void record(Recording& rec, const Inputs& in, const Outputs& out, const std::string& stage = "") const;
  // The checks record() makes, without recording.
  void check(const Inputs& in, const Outputs& out) const;

  const Params& params() const { return params_; }
  bool storage_reads() const { return storage_reads_; }

 private:
  Params params_;
  bool storage_reads_ = false;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
