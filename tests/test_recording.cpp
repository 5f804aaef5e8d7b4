// The recorder: barriers only where hazards exist; a dependent chain in one command buffer;
// re-submission without re-recording.
// pagc-sanitize: engine host code
// pagc-portability: barriers and bindings, on every device configuration
#include <gtest/gtest.h>

#include "ops/elementwise.h"
#include "device_tensor.h"
#include "test_support.h"

using namespace pagc;
using ops::Elementwise;

namespace {
Elementwise::Params add() { return {Elementwise::Kind::Add, ops::Activation::None}; }
Elementwise::Params affine(float a, float b) { return {Elementwise::Kind::Affine, ops::Activation::None, a, b}; }
}  // namespace

TEST(Recording, WriteThenReadGetsExactlyOneBarrier) {
  auto& ctx = test::context();
  auto x = test::upload({100}, test::random_vector(100, 1));
  auto y = test::nan_output({100}), z = test::nan_output({100});
  Elementwise op(ctx, affine(2, 1));
  Recording rec(ctx);
  op.record(rec, x, x, y);  // writes y
  op.record(rec, y, y, z);  // reads y: RAW
  EXPECT_EQ(rec.barrier_count(), 1u);
  rec.submit();
  auto xv = download(ctx, x), zv = download(ctx, z);
  for (int i = 0; i < 100; ++i) EXPECT_FLOAT_EQ(zv[i], 2 * (2 * xv[i] + 1) + 1);
}

TEST(Recording, IndependentDispatchesGetNoBarrier) {
  auto& ctx = test::context();
  auto x = test::upload({64}, test::random_vector(64, 2));
  auto y = test::nan_output({64}), z = test::nan_output({64});
  Elementwise op(ctx, affine(3, 0));
  Recording rec(ctx);
  op.record(rec, x, x, y);
  op.record(rec, x, x, z);  // both only read x, write different ranges
  EXPECT_EQ(rec.barrier_count(), 0u);
  rec.submit();
  auto xv = download(ctx, x), yv = download(ctx, y), zv = download(ctx, z);
  for (int i = 0; i < 64; ++i) {
    EXPECT_FLOAT_EQ(yv[i], 3 * xv[i]);
    EXPECT_FLOAT_EQ(zv[i], 3 * xv[i]);
  }
}

TEST(Recording, WriteAfterReadGetsOneBarrier) {
  auto& ctx = test::context();
  auto x = test::upload({64}, test::random_vector(64, 3));
  auto y = test::nan_output({64});
  auto c = test::upload({64}, std::vector<float>(64, 5.0f));
  Elementwise op(ctx, affine(1, 1));
  Recording rec(ctx);
  op.record(rec, x, x, y);  // reads x
  op.record(rec, c, c, x);  // overwrites x: WAR
  EXPECT_EQ(rec.barrier_count(), 1u);
  rec.submit();
  auto xv = download(ctx, x), yv = download(ctx, y);
  auto orig = test::random_vector(64, 3);
  for (int i = 0; i < 64; ++i) {
    EXPECT_FLOAT_EQ(yv[i], orig[i] + 1);
    EXPECT_FLOAT_EQ(xv[i], 6.0f);
  }
}

TEST(Recording, DisjointSubRangesOfOneBufferAreIndependent) {
  auto& ctx = test::context();
  auto big = test::nan_output({256});
  Tensor lo{big->range.sub(0, 512), {128}}, hi{big->range.sub(512, 512), {128}};
  auto src = test::upload({128}, test::random_vector(128, 4));
  Elementwise op(ctx, affine(1, 0));
  Recording rec(ctx);
  op.record(rec, src, src, lo);
  op.record(rec, src, src, hi);
  EXPECT_EQ(rec.barrier_count(), 0u);
  op.record(rec, lo, lo, hi);  // reads lo (RAW) and rewrites hi (WAW)
  EXPECT_EQ(rec.barrier_count(), 1u);
  rec.submit();
  EXPECT_EQ(download(ctx, hi), download(ctx, src));
}

TEST(Recording, ChainOfSixDependentDispatchesMatchesCpuAndResubmits) {
  auto& ctx = test::context();
  const int n = 1000;
  auto x0 = test::random_vector(n, 5);
  auto bv = test::random_vector(n, 6);
  auto x = test::upload({n}, x0), b = test::upload({n}, bv);
  auto t1 = test::nan_output({n}), t2 = test::nan_output({n});
  Elementwise addop(ctx, add());
  Elementwise gelu(ctx, {Elementwise::Kind::Unary, ops::Activation::Gelu});
  Elementwise scale(ctx, affine(0.5f, -0.25f));
  Elementwise mul(ctx, {Elementwise::Kind::Mul, ops::Activation::None});
  Recording rec(ctx);
  addop.record(rec, x, b, t1);   // t1 = x + b
  gelu.record(rec, t1, t1, t2);  // t2 = gelu(t1)
  scale.record(rec, t2, t2, t1); // t1 = 0.5 t2 - 0.25
  mul.record(rec, t1, b, t2);    // t2 = t1 * b
  addop.record(rec, t2, x, t1);  // t1 = t2 + x
  gelu.record(rec, t1, t1, t2);  // t2 = gelu(t1)
  EXPECT_EQ(rec.dispatch_count(), 6u);
  EXPECT_EQ(rec.barrier_count(), 5u);
  rec.submit();

  std::vector<float> r1, r2;
  Elementwise::reference(add(), x0, bv, r1);
  Elementwise::reference({Elementwise::Kind::Unary, ops::Activation::Gelu}, r1, r1, r2);
  Elementwise::reference(affine(0.5f, -0.25f), r2, r2, r1);
  Elementwise::reference({Elementwise::Kind::Mul, ops::Activation::None}, r1, bv, r2);
  Elementwise::reference(add(), r2, x0, r1);
  Elementwise::reference({Elementwise::Kind::Unary, ops::Activation::Gelu}, r1, r1, r2);
  auto first = download(ctx, t2);
  EXPECT_LE(test::rel_l2(first, r2), 1e-6);  // GELU's erf approximation is within 1.2e-7

  upload(ctx, t2, std::vector<float>(n, std::numeric_limits<float>::quiet_NaN()));
  rec.submit();  // the same recording again
  auto second = download(ctx, t2);
  EXPECT_EQ(first, second);
}

TEST(Recording, RejectsDispatchAfterFinish) {
  auto& ctx = test::context();
  auto x = test::upload({8}, std::vector<float>(8, 1.0f));
  Elementwise op(ctx, affine(1, 0));
  Recording rec(ctx);
  rec.finish();
  EXPECT_THROW(op.record(rec, x, x, x), Error);
}

TEST(Recording, ValidationCatchesAMissingBarrier) {
  // Proves the harness would see a hazard the recorder failed to cover: with barriers switched
  // off, synchronization validation reports the read-after-write.
  auto& ctx = test::context();
  if (!ctx.validation_enabled()) GTEST_SKIP() << "validation layer not installed";
  test::absorb_validation_messages();
  setenv("PAGC_DISABLE_BARRIERS", "1", 1);
  {
    auto x = test::upload({4096}, test::random_vector(4096, 8));
    auto y = test::nan_output({4096});
    Elementwise op(ctx, affine(2, 0));
    Recording rec(ctx);
    op.record(rec, x, x, y);
    op.record(rec, y, y, x);
    EXPECT_EQ(rec.barrier_count(), 0u);
    rec.submit();
  }
  unsetenv("PAGC_DISABLE_BARRIERS");
  EXPECT_GE(test::absorb_validation_messages(), 1u) << "sync validation did not report the hazard";
}

// with_storage_reads: the .storage build of a shader that includes read4.glsl, its texel bindings
// turned into storage ones; a shader with texel inputs but no such build is an Internal error.
TEST(Recording, WithStorageReadsPicksTheStorageBuild) {
  PipelineDesc d;
  d.shader = ShaderId::gemm_broadcast;
  d.bindings = {BindKind::UniformTexel, BindKind::UniformTexel, BindKind::Storage};
  const PipelineDesc s = with_storage_reads(d);
  EXPECT_EQ(s.shader, ShaderId::gemm_broadcast_storage);
  EXPECT_STREQ(s.shader_name(), "gemm_broadcast.storage");
  EXPECT_EQ(s.bindings, (std::vector<BindKind>{BindKind::Storage, BindKind::Storage, BindKind::Storage}));
  EXPECT_FALSE(uses_texel_reads(s));
  PipelineDesc plain;
  plain.shader = ShaderId::gemm;
  plain.bindings = {BindKind::Storage};
  EXPECT_EQ(with_storage_reads(plain).shader, ShaderId::gemm);  // nothing to change
  plain.bindings = {BindKind::UniformTexel};
  try {
    with_storage_reads(plain);
    ADD_FAILURE() << "no error for a shader without a .storage build";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    EXPECT_NE(std::string(e.what()).find("gemm reads texel buffers but has no .storage build"), std::string::npos)
        << e.what();
  }
}
