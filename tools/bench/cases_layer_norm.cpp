// LayerNorm at PanoFormer's token shapes for a 512×1024 input (encoder, bottleneck, decoder),
// the device's kernel and, for comparison, the other one.
#include "ops/layer_norm.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

const Registrar cases([](Registry& r) {
  struct Shape {
    int64_t N, C;
  };
  const Shape shapes[] = {{131072, 32}, {32768, 64}, {8192, 128}, {2048, 256}, {512, 512},  // encoder, bottleneck
                          {2048, 512},  {8192, 256}, {32768, 128}, {131072, 64}};           // decoder
  using V = ops::LayerNorm::Variant;
  for (const Shape& s : shapes)
    for (V v : {V::RowPerLane, V::Cooperative})
      r.add(std::string("layer_norm/") + (v == V::RowPerLane ? "row" : "coop"), dims_str({s.N, s.C}), [s, v](Bench& b) {
        ops::LayerNorm::Params p;
        p.N = s.N;
        p.C = s.C;
        p.variant = v;
        auto& op = b.make<ops::LayerNorm>(b.ctx(), p);
        b.note(v == V::RowPerLane ? "row per lane" : "cooperative");
        op.record(b.rec(), b.random({s.N, s.C}), b.random({s.C}, 0.5f, 1.5f), b.random({s.C}), b.tensor({s.N, s.C}));
      });
});

}  // namespace
}  // namespace pagc::bench
