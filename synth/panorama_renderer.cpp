#include "synth/panorama_renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "synth/procedural_noise.h"
#include "synth/realistic_shading.h"
#include "synth/surface_shading.h"

namespace pagc::synth {

RenderedPanorama render_panorama(const SynthScene& scene, const RenderOptions& o) {
  if (o.height < 4 || o.width != 2 * o.height)
    throw Error(ErrorKind::InvalidArgument, "synthetic panorama size " + std::to_string(o.width) + "x" +
                                                std::to_string(o.height) + ": expected W = 2H with H >= 4");
  if (o.rgb_samples < 1 || o.rgb_samples > 8)
    throw Error(ErrorKind::InvalidArgument,
                "synthetic panorama: rgb_samples " + std::to_string(o.rgb_samples) + " must be in 1..8");
  const int w = o.width, h = o.height, n = o.rgb_samples;
  const size_t count = static_cast<size_t>(w) * h;
  RenderedPanorama r;
  r.width = w;
  r.height = h;
  r.rgb.width = w;
  r.rgb.height = h;
  r.rgb.rgb.resize(3 * count);
  r.depth.resize(count);
  r.label.resize(count);
  r.source.resize(count);
  r.background.resize(count);
  r.linear.resize(3 * count);
  const bool realistic = scene.style == SynthStyle::Realistic;
  const RealisticExposure exposure = realistic ? realistic_exposure(scene) : RealisticExposure{};
  const uint64_t dither_seed = scene.seed * 0x2545F4914F6CDD1DULL + 0x5851F42D4C957F2DULL;
  std::vector<double> theta(w), phi(h);
  for (int x = 0; x < w; ++x) theta[x] = geometry::longitude(x, w);
  for (int y = 0; y < h; ++y) phi[y] = geometry::latitude(y, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const SceneHit centre = cast_scene_ray(scene, theta[x], phi[y]);
      r.depth[i] = centre.t;
      r.label[i] = centre.cls;
      r.source[i] = centre.source;
      r.background[i] = centre.background() ? 1 : 0;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      PixelSolidAngles solid_angles;
      PixelSample ps{dither_seed ^ (static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ULL), 0, n * n, &solid_angles};
      auto shade = [&](const SceneHit& hit, double th, double ph) {
        const Eigen::Vector3d d = geometry::ray_direction(th, ph);
        return realistic ? shade_realistic(scene, exposure, hit, d, ps) : shade_hit(scene, hit, d);
      };
      if (n == 1) {
        c = shade(centre, theta[x], phi[y]);
      } else {
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const double th = geometry::longitude(x + (sx + 0.5) / n - 0.5, w);
            const double ph = geometry::latitude(y + (sy + 0.5) / n - 0.5, h);
            ps.index = sy * n + sx;
            c += shade(cast_scene_ray(scene, th, ph), th, ph);
          }
        c /= static_cast<double>(n * n);
      }
      for (int k = 0; k < 3; ++k) r.linear[3 * i + k] = static_cast<float>(c[k]);
      const double dither = 3.0 * (lattice_hash(x, y, 0, dither_seed) - 0.5);
      for (int k = 0; k < 3; ++k) {
        const double v = 255.0 * std::pow(std::clamp(c[k], 0.0, 1.0), 1.0 / 2.2) + dither;
        r.rgb.rgb[3 * i + k] = static_cast<uint8_t>(std::clamp(std::floor(v + 0.5), 0.0, 255.0));
      }
    }
  }
  return r;
}

}  // namespace pagc::synth
