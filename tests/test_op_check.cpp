// The op check harness itself (tests/support/op_check.h, device_tensor.h): it passes a correct
// kernel, and it reports a wrong one — a perturbed reference, an output left NaN, an element the
// kernel skipped, a size mismatch — with the index to look at; test tensors release themselves.
// pagc-portability: the harness that the op tests rely on, on every device configuration
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "ops/elementwise.h"
#include "op_check.h"
#include "test_support.h"

using namespace pagc;
using ops::Activation;
using ops::Elementwise;

namespace {

const Elementwise::Params kAffine{Elementwise::Kind::Affine, Activation::None, 2.0f, 1.0f};

std::vector<float> affine_reference(const std::vector<float>& a) {
  std::vector<float> ref;
  Elementwise::reference(kAffine, a, a, ref);
  return ref;
}

}  // namespace

TEST(OpCheck, PassesACorrectKernel) {
  const int n = 1000;
  auto av = test::random_vector(n, 1);
  test::OpCheck check;
  const auto& a = check.input({n}, av);
  const auto& o = check.output({n});
  Elementwise op(test::context(), kAffine);
  const auto r = check.run([&](Recording& rec) { op.record(rec, a, a, o); }, o, affine_reference(av),
                           test::Tolerance::max_abs(1e-6));
  EXPECT_TRUE(test::passes(r));
  EXPECT_EQ(r.first_bad, -1);
  EXPECT_EQ(r.non_finite, 0);
  EXPECT_LE(r.rel_l2, 1e-6);
}

TEST(OpCheck, ReportsAWrongResultAtItsIndex) {
  const int n = 1000;
  auto av = test::random_vector(n, 2);
  test::OpCheck check;
  const auto& a = check.input({n}, av);
  const auto& o = check.output({n});
  Elementwise op(test::context(), kAffine);
  check.run([&](Recording& rec) { op.record(rec, a, a, o); });
  // A kernel wrong in one element looks like a reference that differs there.
  auto wrong = affine_reference(av);
  wrong[417] += 0.01f;
  auto r = check.compare(o, wrong, test::Tolerance::max_abs(1e-6));
  EXPECT_FALSE(r) << r;
  EXPECT_EQ(r.first_bad, 417) << r;
  EXPECT_NEAR(r.max_abs, 0.01, 1e-4);
  // Under relative L2 too: one element off by 10% of the RMS, 1000 elements, is rel L2 ≈ 3e-3.
  wrong = affine_reference(av);
  double rms = 0;
  for (float w : wrong) rms += double(w) * w;
  rms = std::sqrt(rms / n);
  wrong[5] += static_cast<float>(0.1 * rms);
  r = check.compare(o, wrong, test::Tolerance::rel_l2(1e-5));
  EXPECT_FALSE(r) << r;
  EXPECT_EQ(r.first_bad, 5) << r;
  EXPECT_NE(r.describe().find("FAILED: rel L2"), std::string::npos) << r;
  EXPECT_NE(r.describe().find("first bad [5]"), std::string::npos) << r;
}

TEST(OpCheck, ReportsAKernelComputingAnotherFunction) {
  // The device runs Add+ReLU; the reference is plain Add: every negative sum differs.
  const int n = 512;
  auto av = test::random_vector(n, 7), bv = test::random_vector(n, 8);
  test::OpCheck check;
  const auto &a = check.input({n}, av), &b = check.input({n}, bv), &o = check.output({n});
  Elementwise relu_add(test::context(), {Elementwise::Kind::Add, Activation::Relu});
  std::vector<float> ref;
  Elementwise::reference({Elementwise::Kind::Add, Activation::None}, av, bv, ref);
  size_t first_negative = 0;
  while (ref[first_negative] >= 0) ++first_negative;
  const auto r = check.run([&](Recording& rec) { relu_add.record(rec, a, b, o); }, o, ref,
                           test::Tolerance::rel_l2(1e-5));
  EXPECT_FALSE(r) << r;
  EXPECT_GT(r.rel_l2, 0.1);
  EXPECT_EQ(r.first_bad, static_cast<int64_t>(first_negative)) << r;
  EXPECT_EQ(r.non_finite, 0);
}

TEST(OpCheck, ReportsAnOutputLeftNaN) {
  const int n = 300;
  auto av = test::random_vector(n, 3);
  test::OpCheck check;
  const auto& o = check.output({n});
  // A kernel that writes nothing: the NaN fill stays.
  const auto r = check.run([](Recording&) {}, o, affine_reference(av), test::Tolerance::rel_l2(1e-3));
  EXPECT_FALSE(r) << r;
  EXPECT_TRUE(std::isinf(r.rel_l2));
  EXPECT_EQ(r.non_finite, n);
  EXPECT_EQ(r.first_bad, 0);
  EXPECT_FALSE(check.compare(o, affine_reference(av), test::Tolerance::max_abs(1e9))) << "NaN passes no bound";
}

TEST(OpCheck, ReportsASkippedElement) {
  const int n = 257;
  auto av = test::random_vector(n, 4);
  test::OpCheck check;
  const auto& a = check.input({n}, av);
  const auto& o = check.output({n});
  Elementwise op(test::context(), kAffine);
  // The op run over all but the last element, as a kernel with an off-by-one grid would.
  const Tensor a_head{a->range.sub(0, 4 * (n - 1)), {n - 1}}, o_head{o->range.sub(0, 4 * (n - 1)), {n - 1}};
  const auto r = check.run([&](Recording& rec) { op.record(rec, a_head, a_head, o_head); }, o,
                           affine_reference(av), test::Tolerance::max_abs(1e-6));
  EXPECT_FALSE(r) << r;
  EXPECT_EQ(r.non_finite, 1);
  EXPECT_EQ(r.first_bad, n - 1) << r;
}

TEST(OpCheck, ReportsASizeMismatch) {
  const auto r = test::compare({1, 2, 3}, {1, 2}, test::Tolerance::max_abs(1));
  EXPECT_FALSE(r);
  EXPECT_NE(r.describe().find("3 output values, reference has 2"), std::string::npos) << r;
}

TEST(DeviceTensor, ReleasesItsMemoryOnceWhenMovedOrDestroyed) {
  const auto before = test::arena().used_bytes();
  {
    test::DeviceTensor a = test::upload({64}, test::random_vector(64, 5));
    EXPECT_GT(test::arena().used_bytes(), before);
    test::DeviceTensor b = std::move(a);
    EXPECT_FALSE(a->range.valid());
    EXPECT_EQ(b.download(), test::random_vector(64, 5));
    b = test::nan_output({16});  // the old range is released, the new one owned
    EXPECT_TRUE(std::isnan(b.download()[0]));
    test::OpCheck check;
    check.input({8}, test::random_vector(8, 6));
    check.output({8});
  }
  EXPECT_EQ(test::arena().used_bytes(), before);
}
