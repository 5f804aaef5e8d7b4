#pragma once
// Exact ray–primitive intersections for the props of the realistic rooms (synth_scene.h): axis
// boxes (slab test), vertical cylinders with flat caps and axis-aligned ellipsoids (quadratics).
// The ray is o + t·d with d a unit vector; only entries from outside with t > t_min count.
#include <Eigen/Core>
#include <vector>

#include "synth/synth_scene.h"

namespace pagc::synth {

struct PrimitiveHit {
  double t = 0.0;
  Eigen::Vector3d normal{0, 0, 0};  // unit, facing the ray's origin
};

// Entry distance into a box, +∞ when the ray misses it, starts inside it or the box is behind.
double box_entry_from(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      Eigen::Vector3d* normal);
// Entry distance into a prop's primitive (+∞ if none) and the outward normal there.
double prop_entry(const Prop& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                  Eigen::Vector3d* normal);

// Whether the ray meets the box at some t in [0, t_max] (origin inside counts): group culling.
bool ray_meets_box(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max);

// First entry into one of the props along o + t·d with t in (t_min, t_max), skipping groups the
// ray misses; t_max if none (with *index −1).
double first_prop_entry(const std::vector<Prop>& props, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        double t_min, double t_max, int* index, Eigen::Vector3d* normal);

// The same entries as distances only, for shadow and occlusion rays: `inv` is 1/d per axis (the
// slab test then multiplies instead of dividing, the bulk of a shadow ray's cost).
double box_distance(const AxisBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv,
                    double t_min);
double first_prop_distance(const std::vector<Prop>& props, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& inv, double t_min, double t_max);

}  // namespace pagc::synth
