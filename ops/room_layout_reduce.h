#pragma once
// PA-BDR's reductions on the GPU in one workgroup (docs/spec/GEOMETRY.md §3.1–§3.3): from the layout
// decoder's per-column boundaries, D_p, the region logits and the pose decoder's (ĥ_c, ĥ_u) to
// column validity, h(x), h_geo, h_c, κ, h_u and the per-column wall range ρ(x), written to a room
// scalars buffer (ops/room_scalars.h) that BackgroundFusion reads. No host round trip: it records
// into the inference's command buffer like any op. The double-precision reference is
// panorama/geometry/background_depth_ref.h (steps (1)–(7)); tests/test_background_depth_gpu.cpp
// compares the two.
#include <optional>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"
#include "ops/room_scalars.h"

namespace pagc::ops {

class RoomLayoutReduce {
 public:
  enum class Estimator : uint32_t { BoundaryPixel = 0 /*E1*/, Horizon = 1 /*E2*/ };
  enum class Aggregate : uint32_t { Mean = 0, TrimmedMean = 1 /*TM25,75*/ };
  enum class Ceiling : uint32_t { Kappa = 0, DepthBased = 1, PerColumn = 2 };
  enum class WallRange : uint32_t { Ceiling = 0, Floor = 1 };  // raw ρ(x) source

  struct Params {
    int64_t H = 0, W = 0;  // W in [4, 4096], W % 4 == 0; H ≥ 8
    // Strided views of the layout tensor: column x's φ_c is float ceil_offset + x·column_stride,
    // its φ_f float floor_offset + x·column_stride. Default: token-major {W, 3} with HorizonNet's
    // order [corner, φ_c, φ_f]; channel-major {3, W} is stride 1, offsets W and 2W.
    int64_t column_stride = 3, ceil_offset = 1, floor_offset = 2;
    Estimator estimator = Estimator::BoundaryPixel;
    Aggregate aggregate = Aggregate::Mean;
    int64_t min_valid_columns = 16;  // N_min ≥ 1
    Ceiling ceiling = Ceiling::Kappa;
    WallRange wall_range = WallRange::Ceiling;
    float height_min = 0.3f, height_max = 5.0f, rho_max = 50.0f;
    // Boundary clip range (docs/spec/GEOMETRY.md §2.1), already rounded inward to floats so that float
    // comparisons decide exactly as the double ones: floor_lat_min = the smallest float ≥
    // 1.5π/H, floor_lat_max = the largest float ≤ π/2 − 1.5π/H, and likewise for the ceiling.
    float floor_lat_min = 0, floor_lat_max = 0, ceil_lat_min = 0, ceil_lat_max = 0;
    // 1.5π/H (nearest float): the distance of the bounds next to the poles from ±π/2. tan of a
    // boundary clamped there is taken as 1/tan(pole_gap), which a float holds far better.
    float pole_gap = 0;
  };

  struct Inputs {
    Tensor layout;                     // at least layout_floats() floats
    Tensor depth;                      // D_p, H·W
    std::optional<Tensor> z_bg, z_ir;  // H·W logits; absent: all background / nothing irregular
    std::optional<Tensor> pose;        // 2 floats (ĥ_c, ĥ_u); absent: no pose decoder
    Tensor rows;                       // H×4 (sin φ, cos φ, φ↑, φ↓), room_scalars.h row table
    std::optional<Tensor> host_wall;   // room_scalars::host_wall_floats(W) (manhattan mode, κ override)
  };

  RoomLayoutReduce(Context& ctx, const Params& params);
  // scalars: room_scalars::floats(W) floats, fully written.
  void record(Recording& rec, const Inputs& in, const Tensor& scalars, const std::string& stage = "") const;
  // The checks record() makes, without recording (lets a composite fail before recording anything).
  void check(const Inputs& in, const Tensor& scalars) const;

  const Params& params() const { return params_; }
  // Floats the strided layout views reach.
  int64_t layout_floats() const;

 private:
  Params params_;
  const Pipeline* pipeline_;
};

}  // namespace pagc::ops
