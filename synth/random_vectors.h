#pragma once
// Random points in boxes for the room generators, drawn in a fixed order (synth_rng.h, "Draw
// order"): the last component first, the order GCC gave the Vec2(r.uniform(..), r.uniform(..))
// expressions these replace, so the rooms stay the same on every compiler.
#include <Eigen/Core>

#include "synth/synth_rng.h"

namespace pagc::synth {

// Uniform in [lo, hi) per component; y is drawn before x.
inline Eigen::Vector2d uniform_vec2(SplitMix64& r, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double y = r.uniform(lo.y(), hi.y());
  const double x = r.uniform(lo.x(), hi.x());
  return {x, y};
}

// Uniform in [lo, hi) per component; z, then y, then x.
inline Eigen::Vector3d uniform_vec3(SplitMix64& r, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double z = r.uniform(lo.z(), hi.z());
  const double y = r.uniform(lo.y(), hi.y());
  const double x = r.uniform(lo.x(), hi.x());
  return {x, y, z};
}

}  // namespace pagc::synth
