#pragma once
// A synthetic scene seen by a camera that is not level: the photo frame's ray d (docs/spec/GEOMETRY.md
// §1.2) looks along R·d in the scene's upright frame (R as in align/gravity_rotation.h, photo →
// upright). Colour exactly as render_panorama makes it (stratified rgb_samples², either style's
// shading, gamma 1/2.2, the same dither), so an identity R gives the same image up to the rounding of the ray round
// trip. Used to test levelling with a known pitch/roll without resampling an upright render.
#include <Eigen/Core>

#include "panorama/image_input.h"
#include "synth/panorama_renderer.h"
#include "synth/synth_scene.h"

namespace pagc::synth {

// Throws pagc::Error(InvalidArgument) on the sizes render_panorama refuses.
RgbImage render_tilted_rgb(const SynthScene& scene, const Eigen::Matrix3d& r_photo_to_upright,
                           const RenderOptions& options);

}  // namespace pagc::synth
