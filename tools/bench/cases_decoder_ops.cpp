// The decoder-side ops at their real shapes for a 512×1024 input: PanoFormer's upsampling
// (ConvTranspose2d k2 s2 into the concat slice), HoHoNet's EHC width upsampling and the
// Upsample1D width step (pano_upsample_w; its convs are conv2d cases), TransEn (MHA, whole layer)
// and the pose decoder's mean. (The nearest ×2 upsampling is fused into conv2d.)
#include "ops/conv_transpose2x2.h"
#include "ops/multi_head_attention.h"
#include "ops/pano_upsample_w.h"
#include "ops/reduce_mean.h"
#include "ops/transen_layer.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

std::string gemm_text(const ops::Gemm& g) { return ops::to_string(g.variant()); }

const Registrar cases([](Registry& r) {
  struct Up {
    int64_t H, W, Cin, Cout;
    const char* where;
  };
  for (const Up& s : {Up{16, 32, 512, 256, "upsample_0"}, Up{32, 64, 512, 128, "upsample_1"},
                      Up{64, 128, 256, 64, "upsample_2"}, Up{128, 256, 128, 32, "upsample_3"}})
    r.add("conv_transpose2x2", dims_str({s.H, s.W, s.Cin}) + "->" + std::to_string(s.Cout), [s](Bench& b) {
      // Written into the first half of the decoder's [upsampled, skip] concat.
      ops::ConvTranspose2x2::Params p{s.H, s.W, s.Cin, s.Cout, 2 * s.Cout, 0, true, ops::Activation::None};
      auto& op = b.make<ops::ConvTranspose2x2>(b.ctx(), p);
      b.note(std::string(s.where) + " gemm " + gemm_text(op.gemm()) + (op.vec4_scatter() ? " + vec4 scatter" : " + scatter"));
      const Tensor bias = b.random({s.Cout});
      op.record(b.rec(), b.random({s.H, s.W, s.Cin}), b.random({4 * s.Cout, s.Cin}, -0.05f, 0.05f), &bias,
                b.tensor({op.scratch_floats()}), b.tensor({2 * s.H, 2 * s.W, 2 * s.Cout}));
    });

  struct Pano {
    int64_t H, W, C, s, halo;
    const char* where;
  };
  for (const Pano& s : {Pano{64, 128, 32, 2, 0, "ehc branch 1"}, Pano{32, 64, 64, 4, 0, "ehc branch 2"},
                        Pano{16, 32, 128, 8, 0, "ehc branch 3"}, Pano{1, 256, 1024, 4, 1, "upsample1d (+halo)"}})
    r.add("pano_upsample_w", dims_str({s.H, s.W, s.C}) + "/s" + std::to_string(s.s), [s](Bench& b) {
      auto& op = b.make<ops::PanoUpsampleW>(b.ctx(), ops::PanoUpsampleW::Params{s.H, s.W, s.C, s.s, s.halo});
      b.note(std::string(s.where) + (op.vec4() ? " vec4" : " scalar"));
      op.record(b.rec(), b.random({s.H, s.W, s.C}), b.tensor({op.out_floats()}));
    });

  for (int64_t L : {256, 64})
    r.add("multi_head_attention", dims_str({L, 1024}) + "/h8", [L](Bench& b) {
      auto& op = b.make<ops::MultiHeadAttention>(b.ctx(), ops::MultiHeadAttention::Params{L, 1024, 8, true});
      b.note(std::to_string(op.params().heads * 4 + 3) + " dispatches, in-place residual");
      ops::MultiHeadAttention::Weights w{b.random({op.packed_in_proj_floats()}, -0.03f, 0.03f),
                                         b.random({1024, 1024}, -0.03f, 0.03f), b.random({1024})};
      Tensor x = b.random({L, 1024});
      op.record(b.rec(), b.random({L, 1024}), w, b.tensor({op.scratch_floats()}), &x, x);
    });
  r.add("transen_layer", "256x1024/h8/ffn2048", [](Bench& b) {
    auto& op = b.make<ops::TransEnLayer>(b.ctx(), ops::TransEnLayer::Params{256, 1024, 8, 2048});
    ops::TransEnLayer::Weights w;
    w.norm1_weight = b.random({1024}, 0.9f, 1.1f);
    w.norm1_bias = b.random({1024}, -0.1f, 0.1f);
    w.attn = {b.random({op.attention().packed_in_proj_floats()}, -0.03f, 0.03f), b.random({1024, 1024}, -0.03f, 0.03f),
              b.random({1024})};
    w.norm2_weight = b.random({1024}, 0.9f, 1.1f);
    w.norm2_bias = b.random({1024}, -0.1f, 0.1f);
    w.linear1_weight = b.random({2048, 1024}, -0.03f, 0.03f);
    w.linear1_bias = b.random({2048});
    w.linear2_weight = b.random({1024, 2048}, -0.02f, 0.02f);
    w.linear2_bias = b.random({1024});
    op.record(b.rec(), b.random({256, 1024}), w, b.tensor({op.scratch_floats()}));
  });

  r.add("reduce_mean", "256x1024", [](Bench& b) {
    auto& op = b.make<ops::ReduceMean>(b.ctx(), ops::ReduceMean::Params{1, 256, 1024});
    b.note("pose decoder pooling");
    op.record(b.rec(), b.random({256, 1024}), b.tensor({1024}));
  });
});

}  // namespace
}  // namespace pagc::bench
