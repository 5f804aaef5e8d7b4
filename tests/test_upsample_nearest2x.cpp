// Nearest ×2 upsampling: a pure copy, so every case is checked bit for bit (random data included),
// outputs NaN-filled, channel slices keep the values around them.
// pagc-portability: the op against its CPU reference, on every device configuration
#include <gtest/gtest.h>

#include <cstring>

#include "ops/upsample_nearest2x.h"
#include "test_support.h"

using namespace pagc;
using test::expect_error;
using ops::UpsampleNearest2x;

namespace {

std::vector<float> run(const UpsampleNearest2x::Params& p, const std::vector<float>& x,
                       const std::vector<float>& init, bool* vec4 = nullptr) {
  auto& ctx = test::context();
  const int64_t ldc = p.ldc ? p.ldc : p.C;
  Tensor xt = test::tensor_from({p.H, p.W, p.C}, x);
  Tensor out = test::nan_tensor({2 * p.H, 2 * p.W, ldc});
  if (!init.empty()) upload(ctx, out, init);
  UpsampleNearest2x op(ctx, p);
  if (vec4) *vec4 = op.vec4();
  Recording rec(ctx);
  op.record(rec, xt, out);
  rec.submit();
  auto r = download(ctx, out);
  test::release(xt);
  test::release(out);
  return r;
}

struct Case {
  int64_t H, W, C, ldc, c_offset;
  bool vec4;  // the path the op should take
};

}  // namespace

class UpsampleNearestShapes : public testing::TestWithParam<Case> {};

TEST_P(UpsampleNearestShapes, BitExact) {
  const Case& k = GetParam();
  UpsampleNearest2x::Params p{k.H, k.W, k.C, k.ldc, k.c_offset};
  const int64_t ldc = k.ldc ? k.ldc : k.C;
  auto x = test::random_vector(k.H * k.W * k.C, static_cast<uint32_t>(k.H * 7 + k.W * 3 + k.C));
  std::vector<float> init, ref;
  if (ldc != k.C) init = ref = test::random_vector(4 * k.H * k.W * ldc, 5);
  UpsampleNearest2x::reference(p, x, ref);
  bool vec4 = false;
  auto got = run(p, x, init, &vec4);
  EXPECT_EQ(vec4, k.vec4);
  ASSERT_EQ(got.size(), ref.size());
  EXPECT_EQ(std::memcmp(got.data(), ref.data(), got.size() * 4), 0) << "max|diff| " << test::max_abs_diff(got, ref);
}

INSTANTIATE_TEST_SUITE_P(Awkward, UpsampleNearestShapes,
                         testing::Values(Case{1, 1, 1, 0, 0, false}, Case{3, 5, 7, 0, 0, false},
                                         Case{2, 9, 4, 0, 0, true}, Case{7, 3, 12, 20, 8, true},
                                         Case{5, 6, 3, 11, 5, false}, Case{4, 4, 8, 10, 2, false},
                                         Case{33, 65, 64, 0, 0, true}, Case{16, 32, 64, 128, 64, true}));

TEST(UpsampleNearest2x, RepeatsEachPixelOverTwoByTwo) {
  // 1×2 pixels, 1 channel: [1, 2] → rows [1,1,2,2], [1,1,2,2].
  auto got = run({1, 2, 1, 0, 0}, {1.0f, 2.0f}, {});
  EXPECT_EQ(got, (std::vector<float>{1, 1, 2, 2, 1, 1, 2, 2}));
}

TEST(UpsampleNearest2x, BadShapesAreClearErrors) {
  auto& ctx = test::context();
  expect_error([&] { UpsampleNearest2x(ctx, {2, 2, 8, 8, 4}); },
               "upsample_nearest2x: output slice [4, +8) exceeds ldc 8");
  expect_error([&] { UpsampleNearest2x(ctx, {2, 0, 8, 0, 0}); }, "H, W, C must be positive, got {2,0,8}");
  UpsampleNearest2x op(ctx, {2, 3, 4, 0, 0});
  Tensor x = test::nan_tensor({3, 2, 4}), bad = test::nan_tensor({2, 3, 5}), out = test::nan_tensor({4, 6, 3});
  Recording rec(ctx);
  expect_error([&] { op.record(rec, bad, out); }, "input [2,3,5] is not {2,3,4}");
  expect_error([&] { op.record(rec, x, out); }, "output [4,6,3] is smaller than {4,6,4}");
  for (auto t : {x, bad, out}) test::release(t);
}
