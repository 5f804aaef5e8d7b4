// PanoFormer reference points: bit for bit against the official tables in the golden files, and
// against an independent long-double evaluation of the formula at the five levels of a 512×1024
// input; plus the spec's worked examples (docs/spec/PANOFORMER.md §2.5) and the col == W cases.
// pagc-portability: the op against its CPU reference, on every device configuration
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "ops/reference_points.h"
#include "network/weights/safetensors.h"
#include "test_support.h"

using namespace pagc;

namespace {

// The formula written out per point in long double, straight from the spec text (no shared code
// with the op): only the final rounding to float32 is common.
std::vector<float> long_double_table(int H, int W) {
  // The official tables use numpy's float64 π, not the exact one: lat0 and lon0 start from it.
  const long double pi64 = static_cast<long double>(M_PI);
  std::vector<float> t(static_cast<size_t>(H) * W * 18);
  for (int h = 0; h < H; ++h)
    for (int w = 0; w < W; ++w)
      for (int k = 0; k < 9; ++k) {
        const int ry = k / 3 - 1, rx = k % 3 - 1;
        const long double dlat = pi64 / H, dlon = 2 * pi64 / W;
        const long double X = tanl(rx * dlon);
        const long double Y = tanl(ry * dlat) / cosl(ry * dlon);
        const long double rho = (rx == 0 && ry == 0) ? 1e-8L : sqrtl(X * X + Y * Y);
        const long double nu = atanl(rho);
        // numpy's cos(arctan(1e-8)) is 1 − 2⁻⁵³ (libm and long double give 1): the official value.
        const long double cos_nu = (rx == 0 && ry == 0) ? 1.0L - 0x1p-53L : cosl(nu);
        const long double lat0 = ((long double)h / H - 0.5L) * pi64;
        const long double lon0 = ((long double)w / W - 0.5L) * 2 * pi64;
        const long double lat = asinl(cos_nu * sinl(lat0) + Y * sinl(nu) * cosl(lat0) / rho);
        const long double dl =
            atanl(X * sinl(nu) / (rho * cosl(lat0) * cos_nu - Y * sinl(lat0) * sinl(nu)));
        const long double row = (lat / pi64 + 0.5L) * H;
        long double col = ((lon0 + dl) / (2 * pi64) + 0.5L) * W;
        col = col - W * floorl(col / W);  // mod W into [0, W]
        float* o = &t[(static_cast<size_t>(h) * W + w) * 18 + 2 * k];
        o[0] = static_cast<float>(row);
        o[1] = static_cast<float>(col);
      }
  return t;
}

// Points whose double-precision value is rounding noise, amplified by asin near ±1 or by atan of
// a huge quotient cancelling lon0 (docs/spec/PANOFORMER.md §2.5 math at the poles). There libm, numpy's SIMD
// functions (which built the official tables) and long double legitimately disagree in the last
// float bits, so these get a stated tolerance instead of bit equality:
//  - row of the centre point at the pole row (asin(−cos ν), ν = 1e-8);
//  - row of the kx = 0 point one kernel row past a pole (h = 1, k = 1; h = H−1, k = 7): it lands
//    ε ≈ Δlat·Δlon²/2 beyond the pole, computed as asin(−1 + ε²/2);
//  - col of the side points at the pole row (h = 0, k = 3, 5): mathematically ≡ 0 mod W, computed
//    as a difference of two doubles near ±π/2;
//  - any value within 1e-5 px of 0: the double math carries ~1e-13 px of absolute error (a
//    difference of angles near ±π), more than float32 resolves there.
bool ill_conditioned(int H, int h, int k, int c, float a, float b) {
  if (std::abs(a) < 1e-5f || std::abs(b) < 1e-5f) return true;
  if (c == 0) return (h == 0 && k == 4) || (h == 1 && k == 1) || (h == H - 1 && k == 7);
  return h == 0 && (k == 3 || k == 5);
}

struct Comparison {
  size_t exact_mismatches = 0;     // outside the ill-conditioned set: must be 0
  size_t noisy_mismatches = 0;     // inside it
  double worst_noisy = 0;          // largest |Δ| (px) inside it; modular in W for cols when asked
  std::string detail;        // first exact mismatches
  std::string noisy_detail;  // first ill-conditioned ones
};

Comparison compare(const std::vector<float>& got, const std::vector<float>& want, int H, int W,
                   bool modular_cols) {
  Comparison m;
  for (size_t i = 0; i < want.size(); ++i) {
    if (std::memcmp(&got[i], &want[i], 4) == 0) continue;
    const int pix = static_cast<int>(i / 18), k = static_cast<int>(i % 18) / 2, c = static_cast<int>(i % 2);
    const int h = pix / W, w = pix % W;
    double d = std::abs(static_cast<double>(got[i]) - want[i]);
    if (c == 1 && modular_cols) d = std::min(d, std::abs(d - W));
    const bool noisy = ill_conditioned(H, h, k, c, got[i], want[i]);
    if (noisy) {
      ++m.noisy_mismatches;
      m.worst_noisy = std::max(m.worst_noisy, d);
    } else {
      ++m.exact_mismatches;
    }
    std::string& detail = noisy ? m.noisy_detail : m.detail;
    if (detail.size() < 400) {
      char buf[160];
      std::snprintf(buf, sizeof buf, " [h=%d w=%d k=%d %s %.9g vs %.9g%s]", h, w, k, c ? "col" : "row",
                    got[i], want[i], noisy ? " noisy" : "");
      detail += buf;
    }
  }
  return m;
}

float at(const std::vector<float>& t, int W, int h, int w, int k, int c) {
  return t[(static_cast<size_t>(h) * W + w) * 18 + 2 * k + c];
}

}  // namespace

TEST(ReferencePoints, MatchesOfficialTablesBitForBit) {
  const std::string shared = test::shared_dir();
  if (shared.empty()) GTEST_SKIP() << "no shared/ folder (PAGC_SHARED_DIR)";
  int levels = 0;
  for (const char* run : {"tiny64", "small128"}) {
    const std::string path = shared + "/golden/" + run + "/pagcnet_refpoints.safetensors";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing";
    SafeTensors st = SafeTensors::open(path);
    for (const std::string& name : st.names()) {
      const Shape s = st.info(name).shape;
      ASSERT_EQ(s.size(), 5u) << name;
      const int H = static_cast<int>(s[1]), W = static_cast<int>(s[2]);
      ASSERT_EQ(name, "ref_" + std::to_string(H) + "x" + std::to_string(W));
      st.expect(name, {1, H, W, 9, 2});
      const auto want = st.float32(name);
      const auto got = ops::reference_points(H, W);
      // Against the official tables a seam flip (W vs ~0) would change sampling: no modular slack.
      const Comparison m = compare(got, want, H, W, false);
      EXPECT_EQ(m.exact_mismatches, 0u) << run << " " << name << ":" << m.detail;
      EXPECT_LE(m.worst_noisy, 1e-6) << run << " " << name << ":" << m.noisy_detail;
      if (m.noisy_mismatches)
        std::printf("  %s %s: %zu ill-conditioned values differ by <= %.3g px:%s\n", run, name.c_str(),
                    m.noisy_mismatches, m.worst_noisy, m.noisy_detail.c_str());
      ++levels;
    }
  }
  EXPECT_EQ(levels, 10);  // 5 levels in each file
}

class ReferencePointLevels : public testing::TestWithParam<int> {};

// Every level of a 512×1024 input, against the long-double evaluation: equal bit for bit.
TEST_P(ReferencePointLevels, EqualsLongDoubleFormula) {
  const int H = GetParam(), W = 2 * H;
  const auto got = ops::reference_points(H, W);
  ASSERT_EQ(got.size(), static_cast<size_t>(H) * W * 18);
  // Seam-side cols are ≡ 0 mod W in exact math; which side double or long double lands on is
  // noise, so compare them modulo W (the official side is checked against the golden tables).
  const Comparison m = compare(got, long_double_table(H, W), H, W, true);
  EXPECT_EQ(m.exact_mismatches, 0u) << H << "x" << W << ":" << m.detail;
  EXPECT_LE(m.worst_noisy, 1e-6) << H << "x" << W << ":" << m.noisy_detail;
  std::printf("  %dx%d: %zu ill-conditioned values differ from long double by <= %.3g px\n", H, W,
              m.noisy_mismatches, m.worst_noisy);
  for (size_t i = 0; i < got.size(); i += 2) {
    ASSERT_TRUE(got[i] >= 0.0f && got[i] <= H) << "row out of [0, H] at " << i;
    ASSERT_TRUE(got[i + 1] >= 0.0f && got[i + 1] <= W) << "col out of [0, W] at " << i;
  }
  // The centre point is the pixel itself.
  for (int h = 0; h < H; h += 7)
    for (int w = 0; w < W; w += 5) {
      EXPECT_NEAR(at(got, W, h, w, 4, 0), h, 2e-5 * H) << h << "," << w;
      EXPECT_EQ(at(got, W, h, w, 4, 1), static_cast<float>(w)) << h << "," << w;
    }
}

INSTANTIATE_TEST_SUITE_P(Input512x1024, ReferencePointLevels, testing::Values(256, 128, 64, 32, 16));

TEST(ReferencePoints, SpecExamplesAt256x512) {
  const int H = 256, W = 512;
  const auto t = ops::reference_points(H, W);
  // Equator: the 3×3 pixel neighbourhood (rows of the kx = 0 column bend by < 1e-4 px).
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR(at(t, W, 128, 256, k, 0), 127 + k / 3, 1e-4) << k;
    EXPECT_EQ(at(t, W, 128, 256, k, 1), 255.0f + k % 3) << k;
  }
  EXPECT_EQ(at(t, W, 128, 256, 4, 0), 128.0f);
  // Pole (0, 0): columns fan out over the whole row (tolerance: the spec rounds to integers).
  const float cols[9] = {64, 0, 448, 384, 0, 128, 448, 0, 64};
  const float rows[9] = {1.41f, 1.00f, 1.41f, 1.00f, 0.0f, 1.00f, 1.41f, 1.00f, 1.41f};
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR(at(t, W, 0, 0, k, 1), cols[k], 5e-3) << k;
    EXPECT_NEAR(at(t, W, 0, 0, k, 0), rows[k], 5e-3) << k;
  }
  // The kx = 0 and ky = 0 points at the pole sit exactly on those columns.
  for (int k : {1, 3, 5, 7}) EXPECT_EQ(at(t, W, 0, 0, k, 1), cols[k]) << k;
}

TEST(ReferencePoints, ColumnCanEqualWAfterTheCast) {
  // At 256×512 three points round to col = 512 exactly (spec §2.5): the sampler must then see
  // them outside the map, so the table keeps them as W, not 0.
  const int H = 256, W = 512;
  const auto t = ops::reference_points(H, W);
  int at_w = 0;
  for (size_t i = 1; i < t.size(); i += 2) at_w += t[i] == static_cast<float>(W);
  EXPECT_EQ(at_w, 3);
  EXPECT_EQ(at(t, W, 0, 384, 5, 1), 512.0f);
  EXPECT_EQ(at(t, W, 126, 511, 8, 1), 512.0f);
  EXPECT_EQ(at(t, W, 130, 511, 2, 1), 512.0f);
}

TEST(ReferencePoints, BadLevelIsAClearError) {
  try {
    ops::reference_points(0, 8);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("level 0x8 must have positive height and width"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ops::reference_points(4, -1), Error);
}
