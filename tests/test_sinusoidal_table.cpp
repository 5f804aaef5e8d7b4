// HoHoNet's sinusoidal positional table: index convention, both layouts, agreement with the
// fp32 formula PyTorch evaluates, and adding it to a sequence on the device.
// pagc-portability: the op against its CPU reference, on every device configuration
#include <gtest/gtest.h>

#include <cmath>

#include "ops/elementwise.h"
#include "ops/sinusoidal_table.h"
#include "op_check.h"
#include "test_support.h"

using namespace pagc;

TEST(SinusoidalTable, IndexConvention) {
  const int64_t d = 8, L = 5;
  auto t = ops::sinusoidal_table(d, L);  // (d, L)
  ASSERT_EQ(t.size(), 40u);
  for (int64_t p = 0; p < L; ++p) {
    EXPECT_FLOAT_EQ(t[0 * L + p], std::sin(double(p)));  // channel 0: frequency 1
    EXPECT_FLOAT_EQ(t[1 * L + p], std::cos(double(p)));  // channel 1: the same frequency
    // Channels 6, 7 share 10000^(−6/8).
    EXPECT_FLOAT_EQ(t[6 * L + p], std::sin(p * std::pow(10000.0, -6.0 / 8.0)));
    EXPECT_FLOAT_EQ(t[7 * L + p], std::cos(p * std::pow(10000.0, -6.0 / 8.0)));
  }
  EXPECT_EQ(t[0], 0.0f);      // sin 0
  EXPECT_EQ(t[1 * L], 1.0f);  // cos 0
}

TEST(SinusoidalTable, TokenMajorIsTheTranspose) {
  const int64_t d = 12, L = 7;
  auto cm = ops::sinusoidal_table(d, L), tm = ops::sinusoidal_table_tokens(L, d);
  for (int64_t c = 0; c < d; ++c)
    for (int64_t p = 0; p < L; ++p) EXPECT_EQ(cm[c * L + p], tm[p * d + c]);
}

TEST(SinusoidalTable, AgreesWithPyTorchsFp32Formula) {
  // PyTorch: div = exp(arange(0, d, 2)·(−ln 10000/d)) and sin/cos(position·div), all in fp32.
  // The fp32 argument p·div carries up to |p|·2^-24 relative error, so |Δ| ≤ ~L·1e-7.
  const int64_t d = 1024, L = 256;
  auto t = ops::sinusoidal_table_tokens(L, d);
  double worst = 0;
  for (int64_t p = 0; p < L; ++p)
    for (int64_t c = 0; c < d; ++c) {
      const float div = std::exp(static_cast<float>(c - c % 2) * static_cast<float>(-std::log(10000.0) / d));
      const float arg = static_cast<float>(p) * div;
      const float ref = c % 2 == 0 ? std::sin(arg) : std::cos(arg);
      worst = std::max(worst, std::abs(double(t[p * d + c]) - ref));
    }
  EXPECT_LE(worst, 3e-5);
  EXPECT_GT(worst, 0.0);  // the tables really are computed differently
}

TEST(SinusoidalTable, AddedToASequenceOnTheDevice) {
  auto& ctx = test::context();
  const int64_t L = 37, d = 64;
  auto x = test::random_vector(L * d, 3), pos = ops::sinusoidal_table_tokens(L, d);
  test::OpCheck check;
  const auto &xt = check.input({L, d}, x), &pt = check.input({L, d}, pos), &out = check.output({L, d});
  ops::Elementwise add(ctx, {ops::Elementwise::Kind::Add});
  std::vector<float> want(x.size());
  for (size_t i = 0; i < want.size(); ++i) want[i] = x[i] + pos[i];
  // One fp32 add: exact.
  EXPECT_TRUE(test::passes(check.run([&](Recording& rec) { add.record(rec, xt, pt, out); }, out, want,
                                     test::Tolerance::max_abs(0))));
}

TEST(SinusoidalTable, BadSizesAreClearErrors) {
  try {
    ops::sinusoidal_table(7, 4);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sinusoidal_table: width d must be positive and even, got 7"), std::string::npos)
        << e.what();
  }
  try {
    ops::sinusoidal_table_tokens(0, 4);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("length L must be positive, got 0"), std::string::npos) << e.what();
  }
}
