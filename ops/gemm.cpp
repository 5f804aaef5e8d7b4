#include "ops/gemm.h"

#include <Eigen/Dense>

#include "ops/elementwise.h"

namespace pagc::ops {
namespace {
Gemm::Params normalised(Gemm::Params p) {
  if (p.lda == 0) p.lda = p.K;
  if (p.ldc == 0) p.ldc = p.N;
  if (p.ldr == 0) p.ldr = p.ldc;
  return p;
}
}  // namespace

Gemm::Gemm(Context& ctx, const Params& params) : params_(normalised(params)) {
  const Params& p = params_;
  require(p.M > 0 && p.N > 0 && p.K > 0, "gemm", "M, N, K must be positive");
  require(p.a_offset + p.K <= p.lda, "gemm", "A slice [" + std::to_string(p.a_offset) + ", +" +
                                                 std::to_string(p.K) + ") exceeds lda " + std::to_string(p.lda));
  require(p.c_offset + p.N <= p.ldc, "gemm", "C slice exceeds ldc");
  require(!p.residual || p.r_offset + p.N <= p.ldr, "gemm", "residual slice exceeds ldr");
  PipelineDesc desc;
  desc.shader = "gemm";
  desc.bindings = {BindKind::Storage, BindKind::Storage, BindKind::Storage, BindKind::Storage,
                   BindKind::Storage};
  desc.push_size = 16;
  desc.constant(0, p.N).constant(1, p.K).constant(2, p.lda).constant(3, p.ldc);
  desc.constant(4, static_cast<uint32_t>(p.act)).constant(5, p.bias).constant(6, p.residual).constant(7, p.ldr);
  pipeline_ = &ctx.pipeline(desc);
}

void Gemm::record(Recording& rec, const Tensor& a, const Tensor& w, const Tensor* bias,
                  const Tensor* residual, const Tensor& c, const std::string& stage) const {
  const Params& p = params_;
  require_size(a, (p.M - 1) * p.lda + p.a_offset + p.K, "gemm", "A");
  require(w.numel() == p.N * p.K, "gemm", "weight " + w.shape_str() + " is not [" + std::to_string(p.N) +
                                              "," + std::to_string(p.K) + "]");
  require_size(c, (p.M - 1) * p.ldc + p.c_offset + p.N, "gemm", "C");
  require(!p.bias || (bias && bias->numel() == p.N), "gemm", "bias must have N elements");
  require(!p.residual || residual, "gemm", "residual tensor missing");
  if (p.residual) require_size(*residual, (p.M - 1) * p.ldr + p.r_offset + p.N, "gemm", "residual");

  struct {
    uint32_t M, a_off, c_off, r_off;
  } push{static_cast<uint32_t>(p.M), static_cast<uint32_t>(p.a_offset), static_cast<uint32_t>(p.c_offset),
         static_cast<uint32_t>(p.r_offset)};
  const BufferRange w_r = w.range.sub(0, w.bytes());
  Dispatch d;
  d.pipeline = pipeline_;
  d.bindings = {{a.range, Access::Read},
                {w_r, Access::Read},
                {p.bias ? bias->range.sub(0, bias->bytes()) : w_r, Access::Read},
                {p.residual ? residual->range : w_r, Access::Read},
                {c.range, Access::ReadWrite}};
  d.groups[0] = div_up(p.M, 64);
  d.groups[1] = div_up(p.N, 8);
  d.push_constants(push);
  d.op = "gemm";
  d.stage = stage;
  d.flops = flops();
  d.bytes = 4ull * (p.M * p.K + p.N * p.K + p.M * p.N * (p.residual ? 2 : 1));
  rec.dispatch(d);
}

void Gemm::reference(const Params& params, const std::vector<float>& a, const std::vector<float>& w,
                     const std::vector<float>* bias, const std::vector<float>* residual,
                     std::vector<float>& c) {
  const Params p = normalised(params);
  using MatD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  MatD A(p.M, p.K), W(p.N, p.K);
  for (int64_t m = 0; m < p.M; ++m)
    for (int64_t k = 0; k < p.K; ++k) A(m, k) = a[m * p.lda + p.a_offset + k];
  for (int64_t n = 0; n < p.N; ++n)
    for (int64_t k = 0; k < p.K; ++k) W(n, k) = w[n * p.K + k];
  MatD C = A * W.transpose();
  const size_t need = static_cast<size_t>((p.M - 1) * p.ldc + p.c_offset + p.N);
  if (c.size() < need) c.resize(need, 0.0f);
  for (int64_t m = 0; m < p.M; ++m)
    for (int64_t n = 0; n < p.N; ++n) {
      double v = C(m, n) + (p.bias ? (*bias)[n] : 0.0);
      float f = reference_activation(static_cast<float>(v), p.act);
      if (p.residual) f += (*residual)[m * p.ldr + p.r_offset + n];
      c[m * p.ldc + p.c_offset + n] = f;
    }
}

}  // namespace pagc::ops
