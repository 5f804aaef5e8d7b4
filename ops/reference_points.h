#pragma once
// PanoFormer's spherical reference points (STLM, docs/spec/PANOFORMER.md §2.5): for every pixel (h, w)
// of an H×W level, the 9 (row, col) positions in pixels of that level where the 3×3 tangent-plane
// kernel centred on the pixel lands after the inverse gnomonic projection, k = ky·3 + kx.
//
// Computed on the host in double with the official formulas and evaluation order (np.arctan, not
// atan2; ρ = 1e-8 at the centre; Y uses cos(r·Δlon); pole-aligned latitudes; numpy's float mod
// W on col), then rounded to float32 — bit-identical to the official tables. After the rounding
// col can be exactly W (it then samples outside the map). Not derived on the GPU on purpose: fp32
// trigonometry would not reproduce the tables.
#include <cstdint>
#include <vector>

namespace pagc::ops {

// cos ν of the centre point as the official tables have it (numpy's, not libm's; see the .cpp).
extern const double kNumpyCentreCosNu;

// [H, W, 9, 2] float32, (row, col) last. Throws pagc::Error for a non-positive or huge level.
std::vector<float> reference_points(int64_t H, int64_t W);

}  // namespace pagc::ops
