// Conv2d at PAGCNet's real shapes for a 512×1024 input: PanoFormer input_proj / dowsample /
// output_proj, the Segmenter convs (19.6 GMAC each head), HoHoNet EHC (pool0 branch, fuse) and
// the depthwise height collapse. The variant column is the chosen plan.
#include "ops/conv2d.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

struct Shape {
  const char* name;
  int64_t H, W, Cin, Cout, kh, kw, s, pad;
  bool circular_w, bias;
  int64_t upsample;
  ops::Activation act;
  int64_t groups = 1;
};

const Registrar cases([](Registry& r) {
  using A = ops::Activation;
  const Shape shapes[] = {
      {"input_proj", 512, 1024, 3, 32, 3, 3, 2, 1, true, true, 1, A::Gelu},
      {"dowsample_0", 256, 512, 32, 64, 4, 4, 2, 1, true, true, 1, A::None},
      {"dowsample_1", 128, 256, 64, 128, 4, 4, 2, 1, true, true, 1, A::None},
      {"dowsample_2", 64, 128, 128, 256, 4, 4, 2, 1, true, true, 1, A::None},
      {"dowsample_3", 32, 64, 256, 512, 4, 4, 2, 1, true, true, 1, A::None},
      {"output_proj (nearest x2 fused)", 256, 512, 64, 1, 3, 3, 1, 1, false, true, 2, A::None},
      {"segmenter conv1 (nearest x2 fused)", 256, 512, 64, 64, 3, 3, 1, 1, false, true, 2, A::Relu},
      {"segmenter conv2", 512, 1024, 64, 1, 3, 3, 1, 1, false, true, 1, A::None},
      {"ehc pool0 conv a", 128, 256, 64, 16, 3, 3, 1, 1, true, false, 1, A::Relu},
      {"ehc pool0 conv b", 128, 256, 16, 16, 3, 3, 1, 1, true, false, 1, A::Relu},
      {"ehc pool3 conv a", 16, 32, 512, 128, 3, 3, 1, 1, true, false, 1, A::Relu},
      {"ehc height collapse (dw 128x1)", 128, 256, 16, 16, 128, 1, 1, 0, false, false, 1, A::None, 16},
      {"ehc fuse 1x1", 1, 256, 240, 1024, 1, 1, 1, 0, false, false, 1, A::Relu},
  };
  for (const Shape& s : shapes)
    r.add("conv2d", dims_str({s.H * s.upsample, s.W * s.upsample, s.Cin}) + "->" + std::to_string(s.Cout) + "/k" +
                        std::to_string(s.kh) + "x" + std::to_string(s.kw) + "s" + std::to_string(s.s),
          [s](Bench& b) {
            ops::Conv2d::Params p;
            p.H = s.H;
            p.W = s.W;
            p.Cin = s.Cin;
            p.Cout = s.Cout;
            p.kh = s.kh;
            p.kw = s.kw;
            p.sh = p.sw = s.s;
            p.ph = p.pw = s.pad;
            p.pad_w = s.circular_w ? ops::Padding::Circular : ops::Padding::Zero;
            p.upsample = s.upsample;
            p.bias = s.bias;
            p.act = s.act;
            p.groups = s.groups;
            auto& op = b.make<ops::Conv2d>(b.ctx(), p);
            b.note(std::string(s.name) + ": " + op.plan_str());
            const Tensor bias = b.random({s.Cout});
            const Tensor w = b.random(op.packed_weight_shape(), -0.05f, 0.05f);
            op.record(b.rec(), b.random({s.H, s.W, s.Cin}), w, s.bias ? &bias : nullptr,
                      b.tensor({op.out_h(), op.out_w(), s.Cout}));
          });
});

}  // namespace
}  // namespace pagc::bench
