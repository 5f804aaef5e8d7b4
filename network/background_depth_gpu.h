#pragma once
// PA-BDR + FMG + adaptive fusion on the GPU (docs/spec/GEOMETRY.md §3, §5; docs/spec/PAGCNET.md §1), recorded into
// the caller's Recording with no readback in between: ops::RoomLayoutReduce (one workgroup:
// column validity, h_geo, h_c, κ, h_u, ρ(x)) then ops::BackgroundFusion (per pixel: D_b, valid,
// w, D_f). Same semantics as compute_background_depth() (background_depth_ref.h), which T2 checks.
//
// Wiring into the inference graph (raw mode):
//   BackgroundDepthGpu geo(ctx, options, H, W);              // at load: pipelines + row table
//   geo.record(rec, {layout, depth, z_bg, z_ir, pose}, {D_b, w, D_f, valid, scalars});
//   ... submit ...;  auto s = geo.read_scalars(ctx, scalars);  // h_c, h_u, κ, sources (optional)
//
// Manhattan mode (docs/spec/PAGCNET.md §1): after the inference submission the host reads the layout back,
// decodes it (decode_manhattan_layout) and fills `host_wall` with upload_host_wall(): the polygon's
// ρ/h_c per column and its κ, or HostWallMode::Raw when the polygon is invalid (the reference's
// fallback). A second, short recording made once with host_wall bound then runs both kernels.
#include <optional>
#include <string>
#include <vector>

#include "engine/arena.h"
#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/background_fusion.h"
#include "ops/room_layout_reduce.h"
#include "panorama/geometry/background_depth_ref.h"

namespace pagc::geometry {

struct GeometryInputs {
  Tensor layout;                     // {W, 3}: per column [corner logit, φ_c, φ_f] (radians); see LayoutView
  Tensor depth;                      // D_p, H·W floats ({H, W} or {H, W, 1})
  std::optional<Tensor> z_bg, z_ir;  // H·W logits; absent: all background / nothing irregular
  std::optional<Tensor> pose;        // {2}: (ĥ_c, ĥ_u); absent: no pose decoder
  std::optional<Tensor> host_wall;   // {host_wall_floats(W)}, filled by upload_host_wall()
};

struct GeometryOutputs {
  Tensor background_depth;  // D_b, H·W (D_p where invalid)
  Tensor weight;            // w, H·W
  Tensor fused_depth;       // D_f, H·W
  Tensor valid;             // valid_b as 0/1, H·W
  Tensor scalars;           // {scalars_floats(W)}: see ops/room_scalars.h
};

// The scalars buffer, read back on the host (after the submission).
struct BackgroundDepthScalars {
  double h_c = 0, h_u = 0;  // NaN when undefined
  std::optional<double> h_pose, h_u_pose, h_geo, h_u_geo, kappa, z1;
  int valid_columns = 0, finite_columns = 0;
  HeightSource height_source = HeightSource::None;
  CeilingSource ceiling_source = CeilingSource::None;
  bool layout_valid = false;
  bool polygon_mode = false;  // ρ(x) came from host_wall
  // per column (W)
  std::vector<uint8_t> column_valid;
  std::vector<double> column_height, column_ceiling, rho, ceiling_used, phi_ceil, phi_floor;
};

// Where φ_c and φ_f sit in the layout tensor (3·W floats): strided views.
struct LayoutView {
  int64_t column_stride = 3, ceil_offset = 1, floor_offset = 2;  // token-major {W, 3}
  static LayoutView channel_major(int width) { return {1, width, 2 * int64_t(width)}; }  // {3, W}
};

enum class HostWallMode { Raw = 0, UnitRange = 1 /*ρ(x)/h_c*/, Metres = 2 /*ρ(x)*/ };
struct HostWallRange {
  HostWallMode mode = HostWallMode::Raw;
  std::vector<double> range;    // W values for UnitRange / Metres; +inf or NaN: no wall hit
  std::optional<double> kappa;  // κ from elsewhere (the decoded polygon, a GT layout)
};

class BackgroundDepthGpu {
 public:
  // The wall-range option applies to raw mode. Throws pagc::Error for unsupported sizes
  // (W % 4 != 0, W > 4096, H < 8) or options.
  BackgroundDepthGpu(Context& ctx, const BackgroundDepthOptions& options, int height, int width,
                     const LayoutView& layout = {});
  BackgroundDepthGpu(const BackgroundDepthGpu&) = delete;
  BackgroundDepthGpu& operator=(const BackgroundDepthGpu&) = delete;

  // Records both kernels (all checks first: a bad call records nothing). This object owns the
  // row table the dispatches read, so it must outlive every recording it recorded into.
  void record(Recording& rec, const GeometryInputs& in, const GeometryOutputs& out,
              const std::string& stage = "pa_bdr") const;

  static int64_t scalars_floats(int width) { return ops::room_scalars::floats(width); }
  static int64_t host_wall_floats(int width) { return ops::room_scalars::host_wall_floats(width); }

  BackgroundDepthScalars read_scalars(Context& ctx, const Tensor& scalars) const;
  // Writes the host wall-range buffer (between submissions; the recording stays valid).
  void upload_host_wall(Context& ctx, const Tensor& host_wall, const HostWallRange& wall) const;

  int height() const { return height_; }
  int width() const { return width_; }
  const BackgroundDepthOptions& options() const { return options_; }
  const Tensor& row_table() const { return rows_; }
  // The two kernels, for benchmarks and tests that run one alone.
  const ops::RoomLayoutReduce& reduce_op() const { return reduce_; }
  const ops::BackgroundFusion& fusion_op() const { return fusion_; }
  ops::RoomLayoutReduce::Inputs reduce_inputs(const GeometryInputs& in) const;
  ops::BackgroundFusion::Inputs fusion_inputs(const GeometryInputs& in, const Tensor& scalars) const;

 private:
  static ops::RoomLayoutReduce::Params reduce_params(const BackgroundDepthOptions& o, int height, int width,
                                                     const LayoutView& layout);
  static ops::BackgroundFusion::Params fusion_params(const BackgroundDepthOptions& o, int height, int width);

  BackgroundDepthOptions options_;
  int height_, width_;
  Arena arena_;  // the row table only
  Tensor rows_;
  ops::RoomLayoutReduce reduce_;
  ops::BackgroundFusion fusion_;
};

}  // namespace pagc::geometry
