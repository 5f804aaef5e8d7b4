#pragma once
// Metric scale from a known camera height (`pagc infer --camera-height M`).
//
// Every metric quantity of PAGCNet scales with the camera height (docs/spec/GEOMETRY.md §4.2 T9: depth,
// D_b, floor plan and h_u are proportional to h_c for a given image), so a camera height the user
// knows fixes the scale: factor s = M / h_c, with h_c the network's estimate (Result::camera_height).
// The estimate must be defined: when h_c is NaN (no pose decoder and too few valid floor-boundary
// columns) there is nothing the given height could be compared with, and the call refuses rather
// than silently writing depth in the network's own scale.
#include "api/pagc.h"

namespace pagc {

// s = known_m / estimated_m. Throws Error(InvalidArgument) when known_m is not finite and > 0, or
// when the estimate is not finite and > 0 (named in the message).
double metric_scale_factor(double estimated_m, double known_m);

// Multiplies every metric field of `r` by s: D_p, D_f, D_b, h_c, h_u and their pose/geometry parts.
// Unitless fields (valid, w, probabilities, κ, the layout's unit-height floor plan and its
// angles) are unchanged; the metric floor plan is decoded.plan_unit times r.camera_height.
void apply_metric_scale(Result& r, double s);

}  // namespace pagc
