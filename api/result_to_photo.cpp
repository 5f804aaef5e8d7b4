#include "api/result_to_photo.h"

#include "panorama/align/pano_rotation.h"

namespace pagc::align {

void rotate_result_maps_to_photo(Result& r, const Eigen::Matrix3d& rot) {
  const Eigen::Matrix3d back = rot.transpose();  // upright → photo
  const auto apply = [&](std::vector<float>& v, MapSampling s) {
    if (!v.empty()) v = rotate_map(v, r.width, r.height, back, s);
  };
  apply(r.predicted_depth, MapSampling::DepthAware);
  apply(r.fused_depth, MapSampling::DepthAware);
  apply(r.background_depth, MapSampling::DepthAware);
  apply(r.background_valid, MapSampling::Nearest);
  apply(r.fusion_weight, MapSampling::Bilinear);
  apply(r.background_prob, MapSampling::Bilinear);
  apply(r.irregular_prob, MapSampling::Bilinear);
}

}  // namespace pagc::align
