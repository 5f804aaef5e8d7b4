#include "ops/reference_points.h"

#include <cmath>
#include <string>

#include "ops/op_util.h"

// Bit-exactness needs every product and sum rounded on its own, as numpy does.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace pagc::ops {
namespace {

// numpy's float remainder (npy_divmod): fmod, then shifted into the divisor's sign; +0 for zero.
// The shift (tiny negative + W) is what can round to W itself.
double numpy_mod(double a, double b) {
  double mod = std::fmod(a, b);
  if (mod != 0.0) {
    if ((b < 0) != (mod < 0)) mod += b;
  } else {
    mod = std::copysign(0.0, b);
  }
  return mod;
}

}  // namespace

const double kNumpyCentreCosNu = 0.99999999999999988898;  // nextafter(1.0, 0.0)

std::vector<float> reference_points(int64_t H, int64_t W) {
  require(H > 0 && W > 0, "reference_points",
          "level " + std::to_string(H) + "x" + std::to_string(W) + " must have positive height and width");
  require(H <= (1 << 15) && W <= (1 << 16), "reference_points",
          "level " + std::to_string(H) + "x" + std::to_string(W) + " is larger than 32768x65536");
  const double pi = M_PI;
  const double dlat = pi / static_cast<double>(H);
  const double dlon = 2.0 * pi / static_cast<double>(W);

  // The 3×3 tangent-plane kernel, [ky][kx], in the official operation order.
  double X[3][3], Y[3][3], rho[3][3], cos_nu[3][3], sin_nu[3][3];
  double ker_x[3], ker_y[3];
  for (int i = 0; i < 3; ++i) {
    const double r = static_cast<double>(i - 1);
    ker_x[i] = std::tan(r * dlon);
    ker_y[i] = std::tan(r * dlat) / std::cos(r * dlon);  // sic: Δlon in the cosine
  }
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx) {
      X[ky][kx] = ker_x[kx];
      Y[ky][kx] = ker_y[ky];
      rho[ky][kx] = std::sqrt(X[ky][kx] * X[ky][kx] + Y[ky][kx] * Y[ky][kx]);
    }
  rho[1][1] = 1e-8;  // the official guard against 0/0 at the centre
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx) {
      const double nu = std::atan(rho[ky][kx]);
      cos_nu[ky][kx] = std::cos(nu);
      sin_nu[ky][kx] = std::sin(nu);
    }
  // The official tables were built with numpy's SIMD cos, which returns 1 − 2⁻⁵³ for
  // cos(arctan(1e-8)) where libm rounds to 1. It matters only at the pole row, where asin(−cos ν)
  // turns that ulp into a centre row of ~1.2e-6·H/256 px instead of 0; take numpy's value.
  cos_nu[1][1] = kNumpyCentreCosNu;

  const double Hd = static_cast<double>(H), Wd = static_cast<double>(W);
  std::vector<double> lon0(W);
  for (int64_t w = 0; w < W; ++w) lon0[w] = (static_cast<double>(w) / Wd - 0.5) * (2.0 * pi);

  std::vector<float> out(static_cast<size_t>(H * W * 18));
  for (int64_t h = 0; h < H; ++h) {
    const double lat0 = (static_cast<double>(h) / Hd - 0.5) * pi;  // row 0 is the pole: no half pixel
    const double sin_l = std::sin(lat0), cos_l = std::cos(lat0);
    double row[9], dl[9];
    for (int ky = 0; ky < 3; ++ky)
      for (int kx = 0; kx < 3; ++kx) {
        const int k = ky * 3 + kx;
        const double lat =
            std::asin(cos_nu[ky][kx] * sin_l + Y[ky][kx] * sin_nu[ky][kx] * cos_l / rho[ky][kx]);
        // np.arctan of the quotient, not atan2: the branch matters near the poles.
        dl[k] = std::atan(X[ky][kx] * sin_nu[ky][kx] /
                          (rho[ky][kx] * cos_l * cos_nu[ky][kx] - Y[ky][kx] * sin_l * sin_nu[ky][kx]));
        row[k] = (lat / pi + 0.5) * Hd;
      }
    for (int64_t w = 0; w < W; ++w) {
      float* o = &out[static_cast<size_t>((h * W + w) * 18)];
      for (int k = 0; k < 9; ++k) {
        const double col = numpy_mod(((dl[k] + lon0[w]) / (2.0 * pi) + 0.5) * Wd, Wd);
        o[2 * k] = static_cast<float>(row[k]);
        o[2 * k + 1] = static_cast<float>(col);
      }
    }
  }
  return out;
}

}  // namespace pagc::ops
