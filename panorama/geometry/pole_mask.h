#pragma once
// --mask-zenith / --mask-nadir: pixels whose ray is within a given angle of the top (zenith) or
// bottom (nadir) pole are left out of the 3D outputs (the tripod, a stitching hole, a logo).
// With φ positive down (docs/spec/GEOMETRY.md §1.1), the angle to the zenith is φ + π/2 and to the nadir
// π/2 − φ.
#include "panorama/geometry/conventions.h"

namespace pagc::geometry {

struct PoleMask {
  double zenith_deg = 0.0;  // 0: nothing masked
  double nadir_deg = 0.0;
  bool masks(double phi) const {
    const double to_rad = kPi / 180.0;
    return phi + kPi / 2 < zenith_deg * to_rad || kPi / 2 - phi < nadir_deg * to_rad;
  }
};

}  // namespace pagc::geometry
