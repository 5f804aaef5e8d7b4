#pragma once
// Ceiling-to-floor height ratio from the layout alone (docs/spec/GEOMETRY.md §2.4 step 2, §3.2 default):
// HorizonNet units put the ceiling at z0 = 50 above the camera;
//   c0(x) = z0 / tan(−φ_c(x)),  z1(x) = −c0(x)·tan φ_f(x),  z1 = TM₂₅,₇₅{z1(x)},  κ = z0/|z1|.
// TM_{p,q}(v) is the mean of the v_i with P_p ≤ v_i ≤ P_q, P = numpy's default percentile
// (linear interpolation at position (n−1)p/100 of the sorted values).
#include <optional>
#include <vector>

namespace pagc::geometry {

constexpr double kHorizonNetZ0 = 50.0;

double percentile_linear(std::vector<double> values, double p);  // p in [0, 100]
double trimmed_mean(const std::vector<double>& values, double p_lo = 25.0, double p_hi = 75.0);
double median(std::vector<double> values);

// Per-column z1(x) in HorizonNet units; the latitudes are clamped as in §2.1 first.
std::vector<double> floor_z_per_column(const double* phi_ceil, const double* phi_floor, int width,
                                       int height, double z0 = kHorizonNetZ0);

struct HeightRatio {
  double z0 = kHorizonNetZ0;
  double z1 = 0.0;     // trimmed mean, < 0
  double kappa = 0.0;  // h_u / h_c = z0 / |z1|
};
// Columns with a non-finite latitude are left out; empty result when no column is usable.
std::optional<HeightRatio> height_ratio_from_boundaries(const double* phi_ceil,
                                                        const double* phi_floor, int width,
                                                        int height);

}  // namespace pagc::geometry
