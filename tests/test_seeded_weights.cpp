// The C++ seeded init must equal tools/reference/seeded_init.py bit for bit: compared with the
// committed weights the Python made for golden_tiny (seed 1).
// pagc-sanitize: host code
#include <gtest/gtest.h>

#include <cstring>

#include "network/model_config.h"
#include "network/weights/safetensors.h"
#include "network/weights/seeded_weights.h"
#include "test_support.h"

using namespace pagc;

TEST(SeededWeights, MatchesPythonBitForBit) {
  const std::string path = test::source_dir() + "/tests/data/golden_tiny/weights.safetensors";
  auto st = SafeTensors::open(path);
  ModelConfig cfg = infer_model_config(st);
  HostWeights py = HostWeights::from_safetensors(st);
  HostWeights cc = seeded_weights(cfg, 1);
  size_t compared = 0;
  for (const auto& [name, t] : cc.all()) {
    ASSERT_TRUE(py.has(name)) << name;
    const auto& p = py.get(name);
    ASSERT_EQ(p.shape, t.shape) << name;
    ASSERT_EQ(std::memcmp(p.data.data(), t.data.data(), t.data.size() * 4), 0) << name;
    ++compared;
  }
  EXPECT_GT(compared, 100u);
  // Every tensor of the file, except computed positional tables, comes from the seed.
  for (const auto& [name, t] : py.all())
    if (name.find("horizon_refine.pos") == std::string::npos) EXPECT_TRUE(cc.has(name)) << name;
}

TEST(SeededWeights, DifferentSeedsDiffer) {
  ModelConfig cfg;
  cfg.img_h = 64;
  cfg.embed_dim = 8;
  cfg.depths.fill(1);
  cfg.layout_dim = 64;
  cfg.transen.ffn = 128;
  cfg.pose_hidden = 32;
  EXPECT_NE(weights_digest(seeded_weights(cfg, 1)), weights_digest(seeded_weights(cfg, 2)));
  EXPECT_EQ(weights_digest(seeded_weights(cfg, 5)), weights_digest(seeded_weights(cfg, 5)));
}
