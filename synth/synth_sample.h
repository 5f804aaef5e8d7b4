#pragma once
// One synthetic training sample: the scene, its rendering and the ground truth derived from the
// enclosed layout (docs/SYNTH.md).
//   corners       HorizonNet corners of the plan at the panorama's W×H
//                 (geometry::corners_from_floor_plan with the true h_c, h_u)
//   columns       per-column φ_c, φ_f and ρ (geometry::render_boundaries)
//   layout_depth  D_b^GT = geometry::render_room_depth(plan, h_c, h_u): the prism of the layout
//   irregular     docs/spec/GEOMETRY.md §5.2: background ∧ valid ∧ |D_b^GT − D| > τ (τ = 0.05 m), with D
//                 the depth as depth.npy stores it (float32) and D_b^GT in double
//   camera        CameraMode::Phone: image.rgb is the simulated camera's output
//                 (camera_pipeline.h) of the rendered scene, with the drawn parameters in
//                 `camera` and what they came to at this size in `camera_applied`. None: image.rgb
//                 is the renderer's own (gamma 1/2.2 + dither) and `camera` is unused. The ground
//                 truth never depends on the camera.
#include <cstdint>
#include <vector>

#include "panorama/geometry/irregular_annotation.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/room_polygon.h"
#include "synth/camera_model.h"
#include "synth/panorama_renderer.h"
#include "synth/room_generator.h"

namespace pagc::synth {

struct SynthGroundTruth {
  geometry::CornerLayout corners;
  geometry::ColumnBoundaries columns;
  std::vector<double> layout_depth;  // H×W, metres
  std::vector<uint8_t> irregular;    // H×W, 0/1
  geometry::IrregularAnnotationOptions irregular_rule;
};

struct SynthSample {
  SynthScene scene;
  RenderOptions render;
  RenderedPanorama image;
  SynthGroundTruth gt;
  CameraOptions camera_options;
  CameraModel camera;
  CameraApplied camera_applied;
};

SynthGroundTruth make_ground_truth(const SynthScene& scene, const RenderedPanorama& image,
                                   const geometry::IrregularAnnotationOptions& rule = {});

SynthSample make_synth_sample(uint64_t seed, const RenderOptions& render,
                              const RoomGeneratorOptions& generator = {}, const CameraOptions& camera = {});

}  // namespace pagc::synth
