#pragma once
// The lens's softness: a Gaussian of σ degrees on the sphere, applied to an equirectangular
// panorama as two 1-D passes. Vertically σ_y = σ·H/180 pixels, continuing across a pole onto the
// opposite column (x + W/2), as the sphere does; horizontally σ_x = σ_y / max(cos φ, 0.25)
// (a row near a pole is a small circle stretched over W pixels), wrapping at θ = ±π. A pass whose
// σ is under 0.25 px is skipped (its kernel would be the identity to 1e-3).
#include "synth/float_rgb_image.h"

namespace pagc::synth {

// In place; *sigma_px gets σ_y (0 when skipped).
void blur_panorama(FloatRgbImage& img, double sigma_deg, double* sigma_px = nullptr);

}  // namespace pagc::synth
