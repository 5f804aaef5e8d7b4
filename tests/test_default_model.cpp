// The committed default model (models/pagc-synth128.safetensors, trained by tools/train, F16) on
// held-out synthetic rooms rendered in-process at its 256×128 input (seeds 990000–990007, never
// used in training; 990003 is the panorama models/example ships): the network depth, the fused
// depth (fused with the w_max of the file's pagc.calibration), the decoded layout and the camera
// height against the renderer's exact ground truth.
// The bounds sit below what this model measured (in the comments), so a broken F16 load, a
// layout-decode or fusion regression, or a retrained model that got worse fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "api/internal/pagc_internal.h"
#include "metrics/depth_metrics.h"
#include "metrics/layout_metrics.h"
#include "synth/synth_sample.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string default_model() { return test::source_dir() + "/models/pagc-synth128.safetensors"; }

struct RoomScore {
  metrics::DepthMetrics dp, df;
  metrics::LayoutMetrics layout;
  double h_c = NAN, h_gt = NAN;
};

TEST(DefaultModel, HeldOutSyntheticRoomsMeetTheirBounds) {
  ASSERT_TRUE(std::filesystem::is_regular_file(default_model())) << default_model() << " is missing";
  Engine engine;  // validation follows $PAGC_VALIDATION, which the test harness sets
  Model model(engine, default_model());
  ASSERT_EQ(model.input_height(), 128);
  // The file's pagc.calibration (tools/results/calibrate_fusion.py) sets the fusion weight cap.
  EXPECT_EQ(model.fusion_weight_max_source(), "model");
  EXPECT_GT(model.fusion_weight_max(), 0.0);
  EXPECT_LT(model.fusion_weight_max(), 1.0);
  synth::RenderOptions ro;
  ro.width = model.input_width();
  ro.height = model.input_height();

  metrics::DepthMetricsAccumulator dp, df;
  metrics::LayoutMetricsAccumulator lay;
  double h_err = 0, h_pose_err = 0;
  const int rooms = 8;
  for (int k = 0; k < rooms; ++k) {
    const uint64_t seed = 990000 + k;
    SCOPED_TRACE("seed " + std::to_string(seed));
    // The renderer's own encoding (--camera none): what the committed model was trained and measured on.
    const synth::SynthSample s = synth::make_synth_sample(seed, ro, {}, synth::CameraOptions{synth::CameraMode::None});
    const Result r = model.run(s.image.rgb);
    ASSERT_EQ(r.predicted_depth.size(), s.image.depth.size());
    const std::vector<float> gt(s.image.depth.begin(), s.image.depth.end());
    const auto mp = metrics::depth_metrics(r.predicted_depth.data(), gt.data(), nullptr, gt.size());
    const auto mf = metrics::depth_metrics(r.fused_depth.data(), gt.data(), nullptr, gt.size());
    ASSERT_GT(mp.count, gt.size() * 9 / 10);  // all but openings' far ends lie within the 10 m mask
    dp.add(mp);
    df.add(mf);
    ASSERT_TRUE(r.layout.has_value());
    geometry::CornerLayout dt;
    dt.width = ro.width;
    dt.height = ro.height;
    if (r.layout->decoded.valid) dt = internal::to_geometry(r.layout->decoded.corners);
    lay.add(metrics::evaluate_layout(dt, s.gt.corners));
    ASSERT_TRUE(std::isfinite(r.camera_height));
    ASSERT_TRUE(r.pose_camera_height.has_value());
    h_err += std::abs(r.camera_height - s.scene.camera_height) / rooms;
    h_pose_err += std::abs(*r.pose_camera_height - s.scene.camera_height) / rooms;
  }
  const auto mp = dp.mean(), mf = df.mean();
  const auto ml = lay.overall();
  std::printf("default model over %d held-out rooms: D_p d1 %.4f AbsRel %.4f RMSE %.4f; D_f d1 %.4f AbsRel %.4f "
              "RMSE %.4f; layout 2D IoU %.4f 3D IoU %.4f; |h_c - gt| %.4f m (pose alone %.4f m)\n",
              rooms, mp.delta1, mp.abs_rel, mp.rmse, mf.delta1, mf.abs_rel, mf.rmse, ml.iou2d, ml.iou3d, h_err,
              h_pose_err);
  // Measured with the committed (fine-tuned, w_max-calibrated) model (lavapipe): D_p δ1 0.947,
  // AbsRel 0.090, RMSE 0.278; D_f δ1 0.954, AbsRel 0.091, RMSE 0.279; layout 2D IoU 0.702, 3D IoU
  // 0.686; |h_c − gt| 0.101 m (pose alone 0.078 m). Over the 300 rooms of docs/RESULTS.md D_f
  // beats D_p by 2.8 % RMSE; on these 8 they are level (with the paper's w_max = 1 fusion cost 16 %
  // here), so the fusion bound guards against a regression (1.05×) rather than restating that
  // target. The other bounds sit about 0.04–0.09 below what was measured.
  EXPECT_GE(mp.delta1, 0.90);
  EXPECT_LE(mp.abs_rel, 0.12);
  EXPECT_GE(mf.delta1, 0.90);
  EXPECT_LE(mf.rmse, 1.05 * mp.rmse);
  EXPECT_GE(ml.iou3d, 0.60);
  EXPECT_LE(h_err, 0.15);
}

}  // namespace
