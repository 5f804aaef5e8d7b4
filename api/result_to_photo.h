#pragma once
// A Result computed on the upright panorama, brought back into the photo's own frame: every
// per-pixel map is re-sampled by Rᵀ (R: photo → upright, gravity_rotation.h) on the same grid.
// Depth (D_p, D_f, D_b) does not blend across jumps (MapSampling::DepthAware), the 0/1 validity
// map takes the nearest pixel, probabilities and the fusion weight are bilinear. The layout, the
// camera height and everything measured in the room stay in the upright (gravity) frame: they
// only make sense there.
#include <Eigen/Core>

#include "api/pagc.h"

namespace pagc::align {

void rotate_result_maps_to_photo(Result& r, const Eigen::Matrix3d& r_photo_to_upright);

}  // namespace pagc::align
