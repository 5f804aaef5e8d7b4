// GEMM against the Eigen reference on awkward shapes, outputs NaN-filled before each run.
#include <gtest/gtest.h>

#include "ops/gemm.h"
#include "test_support.h"

using namespace pagc;
using ops::Activation;
using ops::Gemm;

namespace {

struct Case {
  int64_t M, N, K;
  Activation act;
  bool bias, residual;
};

void run_case(const Gemm::Params& p, uint32_t seed, double tol) {
  auto& ctx = test::context();
  const int64_t lda = p.lda ? p.lda : p.K, ldc = p.ldc ? p.ldc : p.N;
  auto av = test::random_vector(p.M * lda, seed), wv = test::random_vector(p.N * p.K, seed + 1);
  auto bv = test::random_vector(p.N, seed + 2), rv = test::random_vector(p.M * ldc, seed + 3);
  Tensor a = test::tensor_from({p.M, lda}, av), w = test::tensor_from({p.N, p.K}, wv);
  Tensor b = test::tensor_from({p.N}, bv);
  Tensor r = test::tensor_from({p.M, ldc}, rv);
  Tensor c = test::nan_tensor({p.M, ldc});
  std::vector<float> ref(p.M * ldc, std::numeric_limits<float>::quiet_NaN());
  if (p.c_offset || ldc != p.N) {
    // Columns outside the slice must stay untouched: start both from the same known values.
    upload(ctx, c, rv);
    ref = rv;
  }
  Gemm op(ctx, p);
  Recording rec(ctx);
  op.record(rec, a, w, p.bias ? &b : nullptr, p.residual ? &r : nullptr, c);
  rec.submit();
  Gemm::reference(p, av, wv, &bv, &rv, ref);
  auto cv = download(ctx, c);
  EXPECT_LE(test::rel_l2(cv, ref), tol) << "M=" << p.M << " N=" << p.N << " K=" << p.K;
  for (auto t : {a, w, b, r, c}) test::release(t);
}

}  // namespace

class GemmShapes : public testing::TestWithParam<Case> {};

TEST_P(GemmShapes, MatchesEigen) {
  const Case& k = GetParam();
  Gemm::Params p;
  p.M = k.M;
  p.N = k.N;
  p.K = k.K;
  p.act = k.act;
  p.bias = k.bias;
  p.residual = k.residual;
  run_case(p, static_cast<uint32_t>(k.M * 31 + k.N * 7 + k.K), 1e-5);  // fp32 accumulation vs double
}

INSTANTIATE_TEST_SUITE_P(Awkward, GemmShapes,
                         testing::Values(Case{1, 1, 1, Activation::None, false, false},
                                         Case{7, 5, 1, Activation::None, true, false},
                                         Case{33, 17, 3, Activation::Relu, true, false},
                                         Case{129, 65, 37, Activation::Gelu, true, false},
                                         Case{200, 31, 128, Activation::None, true, true},
                                         Case{1000, 96, 24, Activation::Gelu, true, true},
                                         Case{513, 257, 129, Activation::None, false, true},
                                         Case{64, 1024, 256, Activation::Relu, true, false}));

TEST(Gemm, StridedSliceInAndOut) {
  Gemm::Params p;
  p.M = 77;
  p.N = 9;
  p.K = 12;
  p.lda = 40;
  p.a_offset = 20;  // reads columns [20, 32) of a 40-wide row
  p.ldc = 30;
  p.c_offset = 13;  // writes columns [13, 22) of a 30-wide row
  run_case(p, 99, 1e-5);
}

TEST(Gemm, WrongWeightShapeIsAClearError) {
  auto& ctx = test::context();
  Gemm::Params p;
  p.M = 4;
  p.N = 3;
  p.K = 2;
  Gemm op(ctx, p);
  Tensor a = test::nan_tensor({4, 2}), w = test::nan_tensor({3, 3}), b = test::nan_tensor({3}),
         c = test::nan_tensor({4, 3});
  Recording rec(ctx);
  try {
    op.record(rec, a, w, &b, nullptr, c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weight [3,3] is not [3,2]"), std::string::npos) << e.what();
  }
  for (auto t : {a, w, b, c}) test::release(t);
}
