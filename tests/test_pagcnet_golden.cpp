// pagc-heavy-filter: *
// The whole network against the project's PyTorch reference (tests/data, made by
// tools/reference/make_goldens.py), stage by stage: relative L2 ≤ 1e-4 per stage.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/image_input.h"
#include "pipeline/pagcnet_model.h"
#include "pipeline/safetensors.h"
#include "test_support.h"

using namespace pagc;

namespace {

constexpr double kStageTol = 1e-4;

struct Golden {
  std::string dir;
  SafeTensors stages;
};

std::vector<float> golden(const SafeTensors& st, const std::string& name) { return st.float32(name); }

// Runs the model on the golden image with every stage kept.
std::unique_ptr<PagcnetModel> run_model(std::unique_ptr<PagcnetModel> model, const std::string& dir,
                                        NetworkOutputs* out) {
  const RgbImage img = load_panorama(dir + "/image.png");
  model->prepare(0, ModelOptions{true, false});
  *out = model->run(normalise_rgb(img, model->config().input_norm));
  return model;
}

}  // namespace

TEST(PagcnetGolden, TinyEveryStageAndAllFourDecoders) {
  const std::string dir = test::source_dir() + "/tests/data/golden_tiny";
  auto st = SafeTensors::open(dir + "/stages.safetensors");
  auto model = PagcnetModel::from_file(test::context(), dir + "/weights.safetensors");
  NetworkOutputs out;
  model = run_model(std::move(model), dir, &out);
  ASSERT_EQ(out.H, 64);
  ASSERT_EQ(out.W, 128);

  const RgbImage img = load_panorama(dir + "/image.png");
  EXPECT_LE(test::rel_l2(normalise_rgb(img, InputNorm::ImageNet), golden(st, "input")), 1e-7);

  std::vector<std::string> names = {"input_proj", "enc0_blk0_norm1", "enc0_blk0_psa", "enc0_blk0_norm2",
                                    "enc0_blk0_leff", "enc0_blk0_out", "conv"};
  for (int i = 0; i < 4; ++i)
    for (const char* s : {"encoderlayer_", "dowsample_", "upsample_", "decoderlayer_"})
      names.push_back(s + std::to_string(i));
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    const auto ref = golden(st, n);
    const auto got = model->stage(n);
    ASSERT_EQ(got.size(), ref.size());
    EXPECT_LE(test::rel_l2(got, ref), kStageTol);
  }
  EXPECT_LE(test::rel_l2(out.depth, golden(st, "depth")), kStageTol);
  EXPECT_LE(test::rel_l2(out.seg_bg, golden(st, "seg_bg")), kStageTol);
  EXPECT_LE(test::rel_l2(out.seg_ir, golden(st, "seg_ir")), kStageTol);
  EXPECT_LE(test::rel_l2(out.layout, golden(st, "layout")), kStageTol);  // 3×W both
  ASSERT_TRUE(out.has_pose);
  EXPECT_LE(test::rel_l2({out.pose[0], out.pose[1]}, golden(st, "pose")), kStageTol);
  // 1-D decoder intermediates: the golden is channel-major (C×L), the engine token-major (L×C).
  auto transpose = [](const std::vector<float>& lc, size_t C) {
    const size_t L = lc.size() / C;
    std::vector<float> cl(lc.size());
    for (size_t l = 0; l < L; ++l)
      for (size_t c = 0; c < C; ++c) cl[c * L + l] = lc[l * C + c];
    return cl;
  };
  for (const char* dec : {"layout", "pose"}) {
    for (int i = 0; i < 4; ++i) {
      const std::string n = std::string(dec) + "_ehc_branch" + std::to_string(i);
      SCOPED_TRACE(n);
      const auto& shape = st.info(n).shape;  // (C, L)
      EXPECT_LE(test::rel_l2(transpose(model->stage(n), shape[0]), golden(st, n)), kStageTol);
    }
    for (const char* part : {"_ehc", "_transen"}) {
      const std::string n = std::string(dec) + part;
      SCOPED_TRACE(n);
      EXPECT_LE(test::rel_l2(transpose(model->stage(n), st.info(n).shape[0]), golden(st, n)), kStageTol);
    }
  }
  EXPECT_LE(test::rel_l2(transpose(model->stage("layout_upsample1d"), 256), golden(st, "layout_upsample1d")),
            kStageTol);
  EXPECT_LE(test::rel_l2(model->stage("pose_pooled"), golden(st, "pose_pooled")), kStageTol);
}
