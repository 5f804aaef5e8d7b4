// Conv1d (k = 1 and circular k = 3) against the CPU reference: random data over awkward shapes,
// channel-slice outputs, inputs with the halo already in place, bit-exact integer cases and a
// hand-computed circular case; outputs NaN-filled.
// pagc-portability: the op against its CPU reference, on every device configuration
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <limits>

#include "ops/conv1d.h"
#include "test_support.h"

using namespace pagc;
using test::expect_error;
using ops::Activation;
using ops::Conv1d;

namespace {

std::vector<float> integers(size_t n, uint32_t seed, float range) {
  auto v = test::random_vector(n, seed, -range, range);
  for (float& f : v) f = std::round(f);
  return v;
}

// Runs on the device; `init` is the destination's starting content (NaN when empty).
std::vector<float> run(const Conv1d::Params& p, const std::vector<float>& x, const std::vector<float>& w,
                       const std::vector<float>& b, const std::vector<float>& init) {
  auto& ctx = test::context();
  Conv1d op(ctx, p);
  const int64_t ldc = p.ldc ? p.ldc : p.Cout;
  Tensor xt;
  if (p.input_halo) {  // the producer's layout: rows 1..L, halo rows 0 and L+1, stride padded_ld
    const int64_t ld = op.padded_ld();
    std::vector<float> padded(op.padded_floats(), std::numeric_limits<float>::quiet_NaN());
    for (int64_t r = 0; r < p.L + 2; ++r) {
      const int64_t src = (r - 1 + p.L) % p.L;
      std::copy_n(&x[src * p.Cin], p.Cin, &padded[r * ld]);
    }
    xt = test::tensor_from({p.L + 2, ld}, padded);
  } else {
    xt = test::tensor_from({p.L, p.Cin}, x);
  }
  Tensor wt = test::tensor_from({op.packed_weight_floats()}, op.pack_weight(w));
  Tensor bt = test::tensor_from({p.Cout}, b);
  Tensor out = test::nan_tensor({p.L, ldc});
  if (!init.empty()) upload(ctx, out, init);
  Tensor scratch = test::nan_tensor({std::max<int64_t>(op.scratch_floats(), 1)});
  Recording rec(ctx);
  op.record(rec, xt, wt, p.bias ? &bt : nullptr, op.scratch_floats() ? &scratch : nullptr, out);
  rec.submit();
  auto r = download(ctx, out);
  for (auto t : {xt, wt, bt, out, scratch}) test::release(t);
  return r;
}

struct Case {
  int64_t L, Cin, Cout, k;
  bool bias;
  Activation act;
  int64_t ldc, c_offset;
  bool input_halo;
};

}  // namespace

class Conv1dShapes : public testing::TestWithParam<Case> {};

TEST_P(Conv1dShapes, MatchesReference) {
  const Case& k = GetParam();
  Conv1d::Params p{k.L, k.Cin, k.Cout, k.k, k.bias, k.act, k.ldc, k.c_offset, k.input_halo};
  const int64_t ldc = k.ldc ? k.ldc : k.Cout;
  const uint32_t seed = static_cast<uint32_t>(k.L * 7 + k.Cin * 3 + k.Cout + k.k);
  auto x = test::random_vector(k.L * k.Cin, seed), w = test::random_vector(k.Cout * k.Cin * k.k, seed + 1);
  auto b = test::random_vector(k.Cout, seed + 2);
  std::vector<float> init, ref;
  if (ldc != k.Cout) init = ref = test::random_vector(k.L * ldc, seed + 3);
  Conv1d::reference(p, x, w, &b, ref);
  // fp32 accumulation over k·Cin terms (three partial sums for k = 3) vs double.
  EXPECT_LE(test::rel_l2(run(p, x, w, b, init), ref), 1e-5)
      << "L=" << k.L << " Cin=" << k.Cin << " Cout=" << k.Cout << " k=" << k.k;
}

INSTANTIATE_TEST_SUITE_P(
    Awkward, Conv1dShapes,
    testing::Values(Case{1, 1, 1, 1, false, Activation::None, 0, 0, false},
                    Case{1, 3, 2, 3, true, Activation::None, 0, 0, false},  // L = 1: both halo rows are x[0]
                    Case{2, 5, 3, 3, true, Activation::Relu, 0, 0, false},
                    Case{7, 13, 5, 3, false, Activation::None, 0, 0, false},
                    Case{33, 20, 17, 1, true, Activation::Relu, 0, 0, false},
                    Case{50, 12, 3, 1, false, Activation::None, 3, 0, false},     // pred_bon/pred_cor style
                    Case{50, 12, 2, 1, false, Activation::None, 3, 1, false},
                    Case{19, 9, 6, 3, true, Activation::None, 11, 4, false},      // k3 into a slice
                    Case{64, 32, 16, 3, true, Activation::Relu, 0, 0, true},      // halo from the producer
                    Case{31, 7, 9, 1, true, Activation::None, 0, 0, true},
                    Case{129, 64, 40, 3, false, Activation::Relu, 0, 0, false},
                    Case{256, 128, 64, 3, false, Activation::Relu, 0, 0, false}));

TEST(Conv1d, CircularPaddingByHand) {
  // L = 4, one channel, w = [1, 10, 100]: out[l] = x[l−1] + 10·x[l] + 100·x[l+1] (indices mod 4).
  Conv1d::Params p{4, 1, 1, 3, true, Activation::None, 0, 0, false};
  auto got = run(p, {1, 2, 3, 4}, {1, 10, 100}, {0.5f}, {});
  EXPECT_EQ(got, (std::vector<float>{4 + 10 + 200 + 0.5f, 1 + 20 + 300 + 0.5f, 2 + 30 + 400 + 0.5f,
                                     3 + 40 + 100 + 0.5f}));
}

TEST(Conv1d, IntegerDataIsBitExact) {
  for (const Case& k : {Case{23, 17, 9, 3, true, Activation::Relu, 0, 0, false},
                        Case{40, 64, 32, 3, false, Activation::None, 48, 16, false},
                        Case{16, 32, 8, 3, true, Activation::None, 0, 0, true},
                        Case{20, 12, 5, 1, true, Activation::Relu, 0, 0, false}}) {
    Conv1d::Params p{k.L, k.Cin, k.Cout, k.k, k.bias, k.act, k.ldc, k.c_offset, k.input_halo};
    const int64_t ldc = k.ldc ? k.ldc : k.Cout;
    auto x = integers(k.L * k.Cin, 1, 5), w = integers(k.Cout * k.Cin * k.k, 2, 3), b = integers(k.Cout, 3, 9);
    std::vector<float> init, ref;
    if (ldc != k.Cout) init = ref = integers(k.L * ldc, 4, 9);
    Conv1d::reference(p, x, w, &b, ref);
    auto got = run(p, x, w, b, init);
    ASSERT_EQ(got.size(), ref.size());
    EXPECT_EQ(std::memcmp(got.data(), ref.data(), got.size() * 4), 0)
        << "L=" << k.L << " k=" << k.k << " max|diff| " << test::max_abs_diff(got, ref);
  }
}

TEST(Conv1d, FedByPanoUpsampleWithHalo) {
  // HoHoNet's Upsample1D chain without a pad copy: pano_upsample_w ×4 writes the circular halo
  // straight into the conv's padded layout.
  auto& ctx = test::context();
  const int64_t L0 = 24, Cin = 20, Cout = 12;
  Conv1d::Params cp{4 * L0, Cin, Cout, 3, true, Activation::Relu};
  cp.input_halo = true;
  Conv1d conv(ctx, cp);
  ops::PanoUpsampleW::Params up{1, L0, Cin, 4, 1, conv.padded_ld(), 0};
  ops::PanoUpsampleW upsample(ctx, up);
  auto x = test::random_vector(L0 * Cin, 41), w = test::random_vector(Cout * Cin * 3, 42), b = test::random_vector(Cout, 43);
  Tensor xt = test::tensor_from({L0, Cin}, x), padded = test::nan_tensor({conv.padded_floats()}),
         wt = test::tensor_from({conv.packed_weight_floats()}, conv.pack_weight(w)), bt = test::tensor_from({Cout}, b),
         out = test::nan_tensor({4 * L0, Cout});
  Recording rec(ctx);
  upsample.record(rec, xt, padded);
  conv.record(rec, padded, wt, &bt, nullptr, out);
  rec.submit();
  std::vector<float> u, ref;
  ops::PanoUpsampleW::reference({1, L0, Cin, 4, 0}, x, u);
  cp.input_halo = false;
  Conv1d::reference(cp, u, w, &b, ref);
  EXPECT_LE(test::rel_l2(download(ctx, out), ref), 1e-5);
  for (auto t : {xt, padded, wt, bt, out}) test::release(t);
}

TEST(Conv1d, BadShapesAreClearErrors) {
  auto& ctx = test::context();
  expect_error([&] { Conv1d(ctx, {8, 4, 4, 5}); }, "conv1d: kernel size must be 1 or 3, got 5");
  expect_error([&] { Conv1d(ctx, {0, 4, 4, 3}); }, "L, Cin, Cout must be positive, got L=0 Cin=4 Cout=4");
  expect_error([&] { Conv1d(ctx, {8, 4, 4, 3, false, Activation::None, 6, 4}); }, "output slice [4, +4) exceeds ldc 6");
  expect_error([&] { Conv1d(ctx, {8, 4, 4, 3, false, Activation::Relu, 8, 0}); },
               "k = 3 with an activation needs a dense output (ldc = Cout)");
  Conv1d op(ctx, {6, 4, 5, 3, true});
  expect_error([&] { op.pack_weight(std::vector<float>(59)); }, "pack_weight: weight holds 59 floats, expected [5,4,3]");
  Tensor x = test::nan_tensor({6, 4}), bad_x = test::nan_tensor({6, 5}), w = test::nan_tensor({op.packed_weight_floats()}),
         bad_w = test::nan_tensor({5, 4, 3}), b = test::nan_tensor({5}), out = test::nan_tensor({6, 5}),
         small = test::nan_tensor({5, 5}), scratch = test::nan_tensor({op.scratch_floats()});
  Recording rec(ctx);
  expect_error([&] { op.record(rec, bad_x, w, &b, &scratch, out); }, "input [6,5] is not {6,4}");
  expect_error([&] { op.record(rec, x, bad_w, &b, &scratch, out); }, "packed weight [5,4,3] holds 60 floats, expected");
  expect_error([&] { op.record(rec, x, w, nullptr, &scratch, out); }, "bias must have Cout = 5 elements");
  expect_error([&] { op.record(rec, x, w, &b, &scratch, small); }, "output [5,5] is smaller than {6,5}");
  expect_error([&] { op.record(rec, x, w, &b, nullptr, out); }, "needs a scratch tensor for the padded input");
  EXPECT_EQ(rec.dispatch_count(), 0u);
  for (auto t : {x, bad_x, w, bad_w, b, out, small, scratch}) test::release(t);
}
