#pragma once
// CPU reference (double precision) of PA-BDR + FMG + adaptive fusion (docs/spec/GEOMETRY.md §3, §5;
// docs/spec/PAGCNET.md §1 rows PA-BDR, FMG, fusion). Inputs are plain arrays, float or double, so a GPU
// kernel can be run on the very same buffers and compared (T2).
//
// ===== What the GPU kernel (raw mode) must reproduce, in this order =====
// Notation: W×H grid, row-major pixel (y, x) at y·W + x; θ(x) = 2π(x+0.5)/W − π,
// φ(y) = π(y+0.5)/H − π/2 (down positive). sin/cos of φ(y) come from double tables uploaded as
// floats (conventions.h, TrigTables); do not use the built-in sin/cos (2^-11 absolute). Per-column
// tan of a network latitude must be computed accurately too (W values: a careful float
// implementation, or the host).
//  (1) Clamp: φc' = clamp(φc, −π/2 + 1.5π/H, −π/(2H)),  φf' = clamp(φf, 1.5π/H, π/2 − 1.5π/H).
//  (2) κ (layout only): z1(x) = −(50/tan(−φc'))·tan φf'; z1 = TM₂₅,₇₅ over the columns with finite
//      inputs (numpy-linear percentiles, mean of P25 ≤ v ≤ P75); κ = 50/|z1|. No finite column
//      or z1 ≥ 0 → κ undefined.
//  (3) Column validity V (raw, unclamped φf): φf ∈ [1.5π/H, π/2 − 1.5π/H]; y_f = H(φf/π + ½) − ½;
//      y_B = ⌊y_f⌋ + 1 ≤ H−1; at every sampled pixel — the two horizon rows y = ⌊(H−1)/2⌋ and
//      ⌊H/2⌋, and y_B for E1 — z_bg > 0, z_ir ≤ 0 (σ>½ ⇔ z>0), D_p finite and > 0.
//      CeilingMode::DepthBased adds, to the same set V: φc ∈ [−π/2 + 1.5π/H, −π/(2H)],
//      y_A = ⌈y_c⌉ − 1 ≥ 0 and the same pixel test at y_A.
//  (4) Per valid column: E1 h(x) = D_p(x, y_B)·sin φ(y_B)   [h_u(x) = −D_p(x, y_A)·sin φ(y_A)]
//      E2 ρ̂ = ½ Σ_{horizon rows} D_p cos φ;  h(x) = ρ̂ tan φf  [h_u(x) = ρ̂ tan(−φc)].
//  (5) h_geo = mean_V h(x) (option TM₂₅,₇₅), defined iff |V| ≥ N_min (16).
//      h_c = ½(h_pose + h_geo) | h_pose (h_geo undefined) | h_geo (no pose) | undefined;
//      then clamp to [0.3, 5] m.
//  (6) h_u (default κ mode): κ·h_c; κ undefined → ĥ_u; neither → undefined. Clamp [0.3, 5].
//      DepthBased: mean_V h_u(x) when |V| ≥ N_min, else the κ chain. PerColumn: the scalar as in
//      κ mode, and per column h_u(x) = ρ(x)·tan(−φc') replaces it in (8).
//  (7) ρ(x): raw ceiling-driven (default) h_u/tan(−φc'); floor-driven h_c/tan φf';
//      polygon mode h_c·ρ_unit(x). Column usable iff ρ finite, > 0 and ≤ 50 m.
//  (8) Per pixel, s = sin φ(y), c = cos φ(y): D_wall = ρ/c; D_flr = h_c/s if s > 0 else ∞;
//      D_ceil = h_u/(−s) if s < 0 else ∞; D = min of the three.
//      valid_b = h_c, h_u defined ∧ column usable ∧ D finite ∧ D ≤ 20 m.
//  (9) w = w_max·σ(z_bg)·(z_ir > 0 ? 0 : 1)·valid_b  (w_max = 1).
// (10) D_b := valid_b ? D : D_p;  D_f = w·D_b + (1 − w)·D_p.
// A null z_bg means σ(z_bg) = 1 and background everywhere; a null z_ir means nothing irregular.
#include <cstdint>
#include <optional>
#include <vector>

#include "panorama/geometry/background_depth_options.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/geometry/prism_depth.h"

namespace pagc::geometry {

template <class T>
struct BackgroundDepthInputs {
  int width = 0, height = 0;
  const T* phi_ceil = nullptr;      // W, radians (< 0)
  const T* phi_floor = nullptr;     // W, radians (> 0)
  const T* corner_logit = nullptr;  // W; read by the manhattan path only
  const T* depth = nullptr;         // H×W, D_p in metres
  const T* z_bg = nullptr;          // H×W background logits (optional, see above)
  const T* z_ir = nullptr;          // H×W irregular logits (optional)
  std::optional<double> h_pose;     // ĥ_c from the pose decoder
  std::optional<double> h_u_pose;   // ĥ_u from the pose decoder
  const double* wall_range_unit = nullptr;  // W: ρ(x)/h_c of a polygon (mode P); null → raw
  std::optional<double> kappa_override;     // κ from elsewhere (e.g. a GT layout)
};

struct BackgroundDepthResult {
  int width = 0, height = 0;
  // per column
  std::vector<double> phi_ceil, phi_floor;  // clamped
  std::vector<uint8_t> column_valid;        // V
  std::vector<double> column_height;        // h(x) on V, NaN elsewhere
  std::vector<double> column_ceiling;       // depth-based h_u(x) on V (DepthBased), else NaN
  std::vector<double> ceiling_used;         // the h_u applied per column in (8)
  std::vector<double> rho;                  // ρ(x) in metres (+∞ when unusable)
  // scalars
  std::optional<double> kappa;
  std::optional<double> h_geo, h_u_geo;
  int valid_columns = 0;
  std::optional<double> h_pose, h_u_pose;   // echoed (ĥ_u is always reported)
  double h_c = 0.0, h_u = 0.0;              // NaN when undefined
  HeightSource height_source = HeightSource::None;
  CeilingSource ceiling_source = CeilingSource::None;
  bool layout_valid = false;
  bool polygon_mode = false;
  // per pixel, H×W
  std::vector<double> background_depth;     // D_b (D_p where invalid)
  std::vector<uint8_t> background_valid;    // valid_b
  std::vector<SurfaceLabel> label;
  std::vector<double> weight;               // w
  std::vector<double> fused_depth;          // D_f
};

template <class T>
BackgroundDepthResult compute_background_depth(const BackgroundDepthInputs<T>& in,
                                               const BackgroundDepthOptions& opt = {});

// `manhattan` mode: the layout is decoded on the host (layout_decode.h) and ρ(x) is the first
// hit on the polygon; an invalid polygon falls back to raw mode (reported in used_polygon).
struct ManhattanBackgroundDepth {
  LayoutDecodeResult layout;
  BackgroundDepthResult result;
  bool used_polygon = false;
};
template <class T>
ManhattanBackgroundDepth compute_background_depth_manhattan(
    const BackgroundDepthInputs<T>& in, const BackgroundDepthOptions& opt = {},
    const LayoutDecodeOptions& decode = {});

}  // namespace pagc::geometry
