// Fused PanoFormer sampling attention at the real shapes of a 512×1024 input, encoder and decoder
// levels (H×W×C, M heads, head width 32): the fast texel path, then the generic SSBO path as
// baseline. Offsets (within ±2 px) and logits come in one
// {H, W, 27·M} tensor as the concatenated offset/attention GEMM writes them. Dispatch.flops is
// 8 per sample·channel (4 taps × mul+add), so G(sample·channel)/s = GFLOP/s ÷ 8.
#include "ops/pano_sampling_attention.h"
#include "ops/reference_points.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

struct Shape {
  int64_t H, W, C, heads;
  const char* where;
};

const Registrar cases([](Registry& r) {
  const Shape shapes[] = {
      {256, 512, 32, 1, "enc0"},   {128, 256, 64, 2, "enc1"},  {64, 128, 128, 4, "enc2"},
      {32, 64, 256, 8, "enc3"},    {16, 32, 512, 16, "bottleneck"}, {32, 64, 512, 16, "dec0"},
      {64, 128, 256, 8, "dec1"},   {128, 256, 128, 4, "dec2"}, {256, 512, 64, 2, "dec3"},
  };
  for (const Shape& s : shapes)
    for (bool generic : {false, true})
      r.add(generic ? "pano_sampling_attention/generic" : "pano_sampling_attention",
            dims_str({s.H, s.W, s.C}) + "/M" + std::to_string(s.heads), [s, generic](Bench& b) {
              auto p = ops::PanoSamplingAttention::Params::concatenated(s.H, s.W, s.C, s.heads);
              p.generic_path = generic;
              auto& op = b.make<ops::PanoSamplingAttention>(b.ctx(), p);
              b.note(std::string(s.where) + (op.texel_path() ? " texel" : " ssbo") + " ck" +
                     std::to_string(op.channels_per_invocation()) + " (G sample·ch/s = GFLOP/s / 8)");
              Tensor v = b.random({s.H, s.W, s.C});
              Tensor q = b.random({s.H, s.W, 27 * s.heads}, -2.0f, 2.0f);
              Tensor ref = b.tensor({s.H, s.W, 9, 2});
              upload(b.ctx(), ref, ops::reference_points(s.H, s.W));
              op.record(b.rec(), v, q, q, ref, b.tensor({s.H, s.W, s.C}));
            });
});

}  // namespace
}  // namespace pagc::bench
