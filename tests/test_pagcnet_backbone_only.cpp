// A backbone-only model (official PanoFormer names, no decoder keys) runs depth alone, at other
// H×2H with H a multiple of 32: its D_p equals the full model's bit for bit (the decoders do not
// touch the depth path), and other input sizes give finite depth of the right shape.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "api/model_input.h"
#include "panorama/image_input.h"
#include "network/pagcnet_runtime.h"
#include "network/weights/safetensors.h"
#include "test_support.h"

using namespace pagc;

namespace {

bool is_decoder(const std::string& name) {
  for (const char* p : {"seg_bg.", "seg_ir.", "layout.", "pose."})
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

}  // namespace

TEST(PagcnetBackboneOnly, DepthEqualsTheFullModelsAndAnySizeRuns) {
  const std::string dir = test::source_dir() + "/tests/data/golden_tiny";
  auto st = SafeTensors::open(dir + "/weights.safetensors");
  const HostWeights all = HostWeights::from_safetensors(st);
  HostWeights backbone;
  size_t dropped = 0;
  for (const auto& [name, t] : all.all()) {
    if (is_decoder(name)) ++dropped;
    else backbone.set(name, t);
  }
  ASSERT_GT(dropped, 50u);
  ModelConfig cfg = load_model_config(st);
  cfg.decoders.region = cfg.decoders.layout = cfg.decoders.pose = false;
  EXPECT_NE(describe(cfg).find("decoders: depth"), std::string::npos) << describe(cfg);
  EXPECT_FALSE(cfg.fixed_input_size());

  const RgbImage img = load_panorama(dir + "/image.png");
  auto full = PagcnetRuntime::from_file(test::context(), dir + "/weights.safetensors");
  full->prepare();
  const NetworkOutputs want = full->run(normalise_rgb(img, cfg.input_norm));

  PagcnetRuntime model(test::context(), cfg, std::move(backbone));
  model.prepare(64);
  const NetworkOutputs got = model.run(normalise_rgb(img, cfg.input_norm));
  EXPECT_TRUE(got.seg_bg.empty());
  EXPECT_TRUE(got.layout.empty());
  EXPECT_FALSE(got.has_pose);
  EXPECT_FALSE(got.fusion.has_value());
  ASSERT_EQ(got.depth.size(), want.depth.size());
  EXPECT_EQ(std::memcmp(got.depth.data(), want.depth.data(), got.depth.size() * sizeof(float)), 0);

  // Another size, re-prepared on the same weights (one only: every new size is a new set of
  // shader specialisations, about a minute of lavapipe JIT on a cold cache).
  for (int H : {96}) {
    SCOPED_TRACE(H);
    model.prepare(H);
    const NetworkOutputs o = model.run(normalise_rgb(resize_rgb(img, 2 * H, H), cfg.input_norm));
    ASSERT_EQ(o.H, H);
    ASSERT_EQ(o.W, 2 * H);
    ASSERT_EQ(o.depth.size(), size_t(H) * 2 * H);
    double mean = 0;
    for (float d : o.depth) {
      ASSERT_TRUE(std::isfinite(d));
      mean += d;
    }
    EXPECT_GT(model.flops(), 0u);
    std::printf("  %dx%d: D_p mean %.4f, %.3f GFLOP\n", 2 * H, H, mean / o.depth.size(), model.flops() * 1e-9);
  }
  // A size the backbone cannot take is a clear error.
  try {
    model.prepare(100);
    FAIL() << "H = 100 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("32"), std::string::npos) << e.what();
  }
}
