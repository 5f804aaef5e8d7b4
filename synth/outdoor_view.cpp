#include "synth/outdoor_view.h"

#include <algorithm>
#include <cmath>

#include "synth/procedural_noise.h"

namespace pagc::synth {

Eigen::Vector3d outdoor_radiance(const SynthScene& s, const Window& w, const Eigen::Vector3d& d) {
  using Vec3 = Eigen::Vector3d;
  const double elevation = std::asin(std::clamp(-d.y(), -1.0, 1.0));  // y is down
  const double azimuth = std::atan2(d.x(), d.z());
  const uint64_t seed = w.view_seed;
  const Vec3& sky = s.look.sky_radiance;
  // Skyline: buildings are blocks 2–6° wide with hashed heights, trees a smooth band in front.
  const double cell = azimuth * 180.0 / 3.14159265358979 / 4.0;
  const int64_t block = static_cast<int64_t>(std::floor(cell));
  const double building = lattice_hash(block, 1, 0, seed) < 0.55 ? 0.04 + 0.22 * lattice_hash(block, 2, 0, seed) : 0.0;
  const double trees = 0.02 + 0.12 * fractal_noise(azimuth * 9.0, 0.5, 0.0, seed + 9, 3);
  if (elevation < -0.02) {  // ground: lawn or pavement, darker towards the horizon line
    const double g = 0.6 + 0.4 * fractal_noise(azimuth * 20.0, elevation * 40.0, 0.0, seed + 3, 2);
    const Vec3 ground = lattice_hash(0, 0, 5, seed) < 0.5 ? Vec3(0.16, 0.22, 0.09) : Vec3(0.25, 0.24, 0.22);
    return sky.cwiseProduct(ground) * g;
  }
  if (elevation < trees) {
    const double g = 0.7 + 0.3 * fractal_noise(azimuth * 40.0, elevation * 40.0, 0.0, seed + 5, 2);
    return sky.cwiseProduct(Vec3(0.07, 0.11, 0.05)) * g;
  }
  if (elevation < building) {
    const double tone = 0.25 + 0.35 * lattice_hash(block, 3, 0, seed);
    // rows of windows on the facade
    const double row = std::fmod(elevation * 60.0, 1.0), col = std::fmod(std::abs(cell) * 6.0, 1.0);
    const double glass = row > 0.45 && col > 0.35 ? 0.8 : 1.0;
    return sky.cwiseProduct(Vec3(tone, tone * 0.97, tone * 0.93)) * glass;
  }
  const double t = std::clamp(elevation / 1.2, 0.0, 1.0);
  const Vec3 horizon(1.0, 1.0, 1.0), zenith(0.45, 0.62, 1.0);
  const double cloud = 0.85 + 0.3 * fractal_noise(azimuth * 3.0, elevation * 6.0, 0.0, seed + 7, 3);
  return sky.cwiseProduct(horizon + t * (zenith - horizon)) * cloud;
}

}  // namespace pagc::synth
