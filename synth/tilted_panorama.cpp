#include "synth/tilted_panorama.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "synth/procedural_noise.h"
#include "synth/realistic_shading.h"
#include "synth/scene_ray_cast.h"
#include "synth/surface_shading.h"

namespace pagc::synth {

RgbImage render_tilted_rgb(const SynthScene& scene, const Eigen::Matrix3d& r, const RenderOptions& o) {
  if (o.height < 4 || o.width != 2 * o.height || o.rgb_samples < 1 || o.rgb_samples > 8)
    throw Error(ErrorKind::InvalidArgument, "tilted synthetic panorama " + std::to_string(o.width) + "x" +
                                                std::to_string(o.height) + ", rgb_samples " +
                                                std::to_string(o.rgb_samples) + ": expected W = 2H >= 8, 1..8");
  const int w = o.width, h = o.height, n = o.rgb_samples;
  RgbImage img;
  img.width = w;
  img.height = h;
  img.rgb.resize(3 * static_cast<size_t>(w) * h);
  const uint64_t dither_seed = scene.seed * 0x2545F4914F6CDD1DULL + 0x5851F42D4C957F2DULL;  // as render_panorama
  const bool realistic = scene.style == SynthStyle::Realistic;
  const RealisticExposure exposure = realistic ? realistic_exposure(scene) : RealisticExposure{};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      const size_t pixel = static_cast<size_t>(y) * w + x;
      PixelSolidAngles solid_angles;
      PixelSample ps{dither_seed ^ (static_cast<uint64_t>(pixel) * 0x9E3779B97F4A7C15ULL), 0, n * n, &solid_angles};
      for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
          const double px = n == 1 ? x : x + (sx + 0.5) / n - 0.5, py = n == 1 ? y : y + (sy + 0.5) / n - 0.5;
          const Eigen::Vector3d d = r * geometry::pixel_ray(px, py, w, h);
          double th = 0, ph = 0;
          geometry::direction_to_angles(d, &th, &ph);
          const SceneHit hit = cast_scene_ray(scene, th, ph);
          ps.index = sy * n + sx;
          c += realistic ? shade_realistic(scene, exposure, hit, geometry::ray_direction(th, ph), ps)
                         : shade_hit(scene, hit, geometry::ray_direction(th, ph));
        }
      c /= static_cast<double>(n * n);
      const double dither = 3.0 * (lattice_hash(x, y, 0, dither_seed) - 0.5);
      const size_t i = static_cast<size_t>(y) * w + x;
      for (int k = 0; k < 3; ++k) {
        const double v = 255.0 * std::pow(std::clamp(c[k], 0.0, 1.0), 1.0 / 2.2) + dither;
        img.rgb[3 * i + k] = static_cast<uint8_t>(std::clamp(std::floor(v + 0.5), 0.0, 255.0));
      }
    }
  return img;
}

}  // namespace pagc::synth
