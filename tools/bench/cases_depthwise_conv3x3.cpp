// LeFF's depthwise 3×3 (+ GELU) on the hidden map (4·dim channels) of every PanoFormer stage
// for a 512×1024 input.
#include "ops/depthwise_conv3x3.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

const Registrar cases([](Registry& r) {
  struct Shape {
    int64_t H, W, C;
    const char* where;
  };
  const Shape shapes[] = {{256, 512, 128, "enc0"}, {128, 256, 256, "enc1"}, {64, 128, 512, "enc2"},
                          {32, 64, 1024, "enc3"},  {16, 32, 2048, "bottleneck"}, {32, 64, 2048, "dec0"},
                          {64, 128, 1024, "dec1"}, {128, 256, 512, "dec2"},  {256, 512, 256, "dec3"}};
  for (const Shape& s : shapes)
    r.add("depthwise_conv3x3", dims_str({s.H, s.W, s.C}), [s](Bench& b) {
      auto& op = b.make<ops::DepthwiseConv3x3>(b.ctx(), ops::DepthwiseConv3x3::Params{s.H, s.W, s.C});
      b.note(std::string(s.where) + " +gelu");
      const Tensor bias = b.random({s.C});
      op.record(b.rec(), b.random({s.H, s.W, s.C}), b.random({s.C, 1, 3, 3}, -0.3f, 0.3f), &bias,
                b.tensor({s.H, s.W, s.C}));
    });
});

}  // namespace
}  // namespace pagc::bench
