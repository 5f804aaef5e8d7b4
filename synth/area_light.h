#pragma once
// Geometry of the realistic style's area lights (synth_scene.h AreaLight): points on them for
// shadow rays, and the exact unoccluded irradiance they give a surface point.
//
// The irradiance of a Lambertian emitter of radiance L is E = L·Ω⊥, Ω⊥ the projected solid
// angle of the emitter seen from the point. For a polygon it has Lambert's closed form (the sum
// over the polygon's edges of the angle each subtends times the cosine of its plane with the
// normal, halved), after clipping the polygon to the half-space in front of the surface. A disc is
// the 12-gon of the same area. The shading then multiplies E by the fraction of stratified points
// on the light that a shadow ray reaches, so soft shadows keep the exact unshadowed falloff and
// the noise stays in the penumbrae.
#include <Eigen/Core>

#include "synth/synth_scene.h"

namespace pagc::synth {

// Ω⊥ of the light seen from p with unit normal n, in steradians (0 behind the light or surface).
double projected_solid_angle(const AreaLight& light, const Eigen::Vector3d& p, const Eigen::Vector3d& n);

// The point of the light at (u, v) ∈ [0, 1)²: bilinear over the rectangle, the concentric map
// onto the disc (equal areas to equal areas, so stratified (u, v) give stratified points).
Eigen::Vector3d light_point(const AreaLight& light, double u, double v);

// Whether a point lies on the light (in its plane, within its outline): lamps drawn on the ceiling.
bool light_covers(const AreaLight& light, const Eigen::Vector3d& p);
// The same for a point known to lie in the light's plane up to rounding (a ray–plane hit).
bool light_covers_loose(const AreaLight& light, const Eigen::Vector3d& p);

}  // namespace pagc::synth
