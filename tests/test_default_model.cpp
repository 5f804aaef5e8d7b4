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
#include "panorama/result_layout.h"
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
    if (r.layout->decoded.valid) dt = to_geometry(r.layout->decoded.corners);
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
  // Measured with the committed model (lavapipe), the one fine-tuned for real photos on 80 %
  // realistic rooms (models/README.md): D_p δ1 0.932, AbsRel 0.127, RMSE 0.319; D_f δ1 0.937,
  // AbsRel 0.125, RMSE 0.318; layout 2D IoU 0.704, 3D IoU 0.681; |h_c − gt| 0.119 m (pose alone
  // 0.087 m). These plain rooms are not its target any more: the model before it measured D_p δ1 0.947,
  // AbsRel 0.090, 3D IoU 0.686, |h_c − gt| 0.101 m here. The bounds moved with it; they stay about
  // 0.02–0.05 from what was measured, so a broken F16 load, a layout-decode or fusion regression,
  // or a worse retrained model still fails. On these 8 rooms D_f and D_p are level, so the fusion
  // bound guards against a regression (1.05×).
  EXPECT_GE(mp.delta1, 0.89);
  EXPECT_LE(mp.abs_rel, 0.16);
  EXPECT_GE(mf.delta1, 0.89);
  EXPECT_LE(mf.rmse, 1.05 * mp.rmse);
  EXPECT_GE(ml.iou3d, 0.62);
  EXPECT_LE(h_err, 0.16);
}

}  // namespace
