// GEMM at PAGCNet's shapes for a 512×1024 input (M = tokens, N = out, K = in), each with the
// generic kernel (the baseline), the device's fast kernel and the rolled kernel, back to back.
#include "ops/gemm.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

struct Shape {
  int64_t M, N, K;
  ops::Activation act;
  bool residual;  // in place: C += f(A·Wᵀ)
};

std::string plan_text(const ops::Gemm& op) {
  const ops::GemmPlan& p = op.plan();
  if (p.variant == ops::GemmVariant::Rolled)
    return "rolled ns" + std::to_string(p.ns) + " r" + std::to_string(p.rm) + " kb" + std::to_string(p.kb) + " wg" + std::to_string(p.wg);
  if (p.variant != ops::GemmVariant::Broadcast) return ops::to_string(p.variant);
  std::string s = "broadcast ns" + std::to_string(p.ns) + " nc" + std::to_string(p.nc) + " wg" +
                  std::to_string(p.wg) + " o" + std::to_string(p.order);
  if (p.tail_ns) s += " tail" + std::to_string(p.tail_ns);
  return s;
}

const Registrar cases([](Registry& r) {
  using A = ops::Activation;
  const Shape shapes[] = {
      {131072, 32, 32, A::None, false},    // level-0 q / v / out projections
      {131072, 128, 32, A::Gelu, false},   // level-0 LeFF fc1
      {131072, 32, 128, A::None, true},    // level-0 LeFF fc2 (+ residual)
      {131072, 27, 32, A::None, false},    // offsets + attention weights, 1 head
      {32768, 64, 64, A::None, false},     // level 1
      {32768, 256, 64, A::Gelu, false},
      {32768, 64, 256, A::None, true},
      {8192, 128, 128, A::None, false},    // level 2
      {8192, 512, 128, A::Gelu, false},
      {8192, 128, 512, A::None, true},
      {2048, 256, 256, A::None, false},    // level 3
      {2048, 1024, 256, A::Gelu, false},
      {2048, 256, 1024, A::None, true},
      {512, 512, 512, A::None, false},     // bottleneck
      {512, 2048, 512, A::Gelu, false},
      {2048, 512, 512, A::None, false},    // decoder 0
      {2048, 2048, 512, A::Gelu, false},
      {256, 1024, 1024, A::None, false},   // layout decoder
      {256, 2048, 1024, A::None, false},
      {256, 3072, 1024, A::None, false},
  };
  for (const Shape& s : shapes)
    for (ops::GemmVariant v : {ops::GemmVariant::Generic, ops::GemmVariant::Fast, ops::GemmVariant::Rolled})
      r.add(std::string("gemm/") + ops::to_string(v), dims_str({s.M, s.N, s.K}), [s, v](Bench& b) {
        ops::Gemm::Params p;
        p.M = s.M;
        p.N = s.N;
        p.K = s.K;
        p.act = s.act;
        p.residual = s.residual;
        auto& op = b.make<ops::Gemm>(b.ctx(), p, v);
        b.note(plan_text(op) + (s.act != A::None ? std::string(" +") + ops::to_string(s.act) : "") +
               (s.residual ? " +res" : ""));
        Tensor a = b.random({s.M, s.K}), w = b.random({s.N, s.K}, -0.1f, 0.1f), bias = b.random({s.N});
        Tensor c = b.random({s.M, s.N});
        op.record(b.rec(), a, w, &bias, s.residual ? &c : nullptr, c);
      });
});

}  // namespace
}  // namespace pagc::bench
