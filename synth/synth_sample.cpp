#include "synth/synth_sample.h"

#include <utility>

#include "synth/camera_pipeline.h"

namespace pagc::synth {

SynthGroundTruth make_ground_truth(const SynthScene& scene, const RenderedPanorama& image,
                                   const geometry::IrregularAnnotationOptions& rule) {
  const double h_c = scene.camera_height, h_u = scene.ceiling_distance();
  SynthGroundTruth gt;
  gt.irregular_rule = rule;
  gt.corners = geometry::corners_from_floor_plan(scene.plan, h_c, h_u, image.width, image.height);
  gt.columns = geometry::render_boundaries(scene.plan, h_c, h_u, image.width);
  gt.layout_depth = geometry::render_room_depth(scene.plan, h_c, h_u, image.width, image.height).depth;
  // The rule sees the depth as depth.npy stores it (float32), so the files agree with it exactly.
  std::vector<double> stored(image.depth.size());
  for (size_t i = 0; i < stored.size(); ++i) stored[i] = static_cast<float>(image.depth[i]);
  gt.irregular = geometry::irregular_annotation(image.background, stored, gt.layout_depth, rule);
  return gt;
}

SynthSample make_synth_sample(uint64_t seed, const RenderOptions& render, const RoomGeneratorOptions& generator,
                              const CameraOptions& camera) {
  SynthSample s;
  s.scene = generate_room(seed, generator);
  s.render = render;
  s.image = render_panorama(s.scene, render);
  s.gt = make_ground_truth(s.scene, s.image);
  // The one place the final rgb is decided: the camera replaces the renderer's encoding.
  s.camera_options = camera;
  if (camera.mode == CameraMode::Phone) {
    s.camera = draw_camera_model(seed);
    CameraOutput out = apply_camera(camera_input_linear(s.image), s.camera);
    s.image.rgb = std::move(out.rgb);
    s.camera_applied = out.applied;
  }
  return s;
}

}  // namespace pagc::synth
