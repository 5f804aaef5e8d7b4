#include "panorama/align/pano_rotation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::align {

namespace {

// The source pixel of every destination pixel, computed once per call.
struct SourceGrid {
  std::vector<float> sx, sy;
};

SourceGrid source_grid(const Eigen::Matrix3d& r, int w, int h) {
  SourceGrid g;
  g.sx.resize(static_cast<size_t>(w) * h);
  g.sy.resize(g.sx.size());
  const Eigen::Matrix3d rt = r.transpose();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d d = rt * geometry::pixel_ray(x, y, w, h);
      double th = 0, ph = 0;
      geometry::direction_to_angles(d, &th, &ph);
      const size_t i = static_cast<size_t>(y) * w + x;
      g.sx[i] = static_cast<float>(geometry::column_of(th, w));
      g.sy[i] = static_cast<float>(geometry::row_of(ph, h));
    }
  return g;
}

// The four neighbours of a continuous source pixel and their bilinear weights.
struct Taps {
  int x0, x1, y0, y1;
  double fx, fy;
};

Taps taps(double sx, double sy, int w, int h) {
  const double fx0 = std::floor(sx), fy0 = std::floor(sy);
  Taps t;
  t.fx = sx - fx0;
  t.fy = sy - fy0;
  t.x0 = geometry::wrap_column(static_cast<int>(fx0), w);
  t.x1 = geometry::wrap_column(static_cast<int>(fx0) + 1, w);
  t.y0 = std::clamp(static_cast<int>(fy0), 0, h - 1);
  t.y1 = std::clamp(static_cast<int>(fy0) + 1, 0, h - 1);
  return t;
}

void require_grid(size_t n, int w, int h, const char* what) {
  if (w < 1 || h < 1 || n != static_cast<size_t>(w) * h)
    throw Error(ErrorKind::InvalidArgument, std::string("rotate ") + what + ": " + std::to_string(n) +
                                                " values for a " + std::to_string(w) + "x" + std::to_string(h) +
                                                " grid");
}

bool is_identity(const Eigen::Matrix3d& r) { return (r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() == 0.0; }

}  // namespace

Eigen::Vector2d source_pixel(const Eigen::Matrix3d& r, double x, double y, int w, int h) {
  double th = 0, ph = 0;
  geometry::direction_to_angles(r.transpose() * geometry::pixel_ray(x, y, w, h), &th, &ph);
  return {geometry::column_of(th, w), geometry::row_of(ph, h)};
}

Eigen::Vector2d map_pixel(const Eigen::Matrix3d& r, double x, double y, int w, int h) {
  // A copy transposed in place: constructing from r.transpose() trips GCC 12's
  // -Wmaybe-uninitialized inside Eigen's aliasing assertion (builds without NDEBUG).
  Eigen::Matrix3d rt = r;
  rt.transposeInPlace();
  return source_pixel(rt, x, y, w, h);
}

RgbImage rotate_panorama(const RgbImage& image, const Eigen::Matrix3d& r) {
  const int w = image.width, h = image.height;
  if (image.rgb.size() != 3 * static_cast<size_t>(w) * h || w < 1 || h < 1)
    throw Error(ErrorKind::InvalidArgument, "rotate panorama: RGB buffer does not match its size");
  if (is_identity(r)) return image;
  const SourceGrid g = source_grid(r, w, h);
  RgbImage out;
  out.width = w;
  out.height = h;
  out.rgb.resize(image.rgb.size());
  for (size_t i = 0; i < g.sx.size(); ++i) {
    const Taps t = taps(g.sx[i], g.sy[i], w, h);
    const uint8_t* p00 = &image.rgb[3 * (static_cast<size_t>(t.y0) * w + t.x0)];
    const uint8_t* p01 = &image.rgb[3 * (static_cast<size_t>(t.y0) * w + t.x1)];
    const uint8_t* p10 = &image.rgb[3 * (static_cast<size_t>(t.y1) * w + t.x0)];
    const uint8_t* p11 = &image.rgb[3 * (static_cast<size_t>(t.y1) * w + t.x1)];
    for (int c = 0; c < 3; ++c) {
      const double top = p00[c] + t.fx * (p01[c] - p00[c]);
      const double bottom = p10[c] + t.fx * (p11[c] - p10[c]);
      const double v = top + t.fy * (bottom - top);
      out.rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(std::floor(v + 0.5), 0.0, 255.0));
    }
  }
  return out;
}

std::vector<float> rotate_map(const std::vector<float>& values, int w, int h, const Eigen::Matrix3d& r,
                              MapSampling sampling, double depth_jump) {
  require_grid(values.size(), w, h, "map");
  if (is_identity(r)) return values;
  const SourceGrid g = source_grid(r, w, h);
  std::vector<float> out(values.size());
  for (size_t i = 0; i < g.sx.size(); ++i) {
    const Taps t = taps(g.sx[i], g.sy[i], w, h);
    const float v00 = values[static_cast<size_t>(t.y0) * w + t.x0];
    const float v01 = values[static_cast<size_t>(t.y0) * w + t.x1];
    const float v10 = values[static_cast<size_t>(t.y1) * w + t.x0];
    const float v11 = values[static_cast<size_t>(t.y1) * w + t.x1];
    const auto nearest = [&] {
      const bool right = t.fx >= 0.5, below = t.fy >= 0.5;
      return below ? (right ? v11 : v10) : (right ? v01 : v00);
    };
    bool blend = sampling == MapSampling::Bilinear;
    if (sampling == MapSampling::DepthAware) {
      const float lo = std::min({v00, v01, v10, v11}), hi = std::max({v00, v01, v10, v11});
      blend = std::isfinite(lo) && std::isfinite(hi) && lo > 0.0f && hi <= lo * (1.0 + depth_jump);
    }
    if (!blend) {
      out[i] = nearest();
      continue;
    }
    const double top = v00 + t.fx * (static_cast<double>(v01) - v00);
    const double bottom = v10 + t.fx * (static_cast<double>(v11) - v10);
    out[i] = static_cast<float>(top + t.fy * (bottom - top));
  }
  return out;
}

void rotate_points(std::vector<float>& xyz, const Eigen::Matrix3d& r) {
  if (xyz.size() % 3) throw Error(ErrorKind::InvalidArgument, "rotate points: size is not a multiple of 3");
  for (size_t i = 0; i < xyz.size(); i += 3) {
    const Eigen::Vector3d p = r * Eigen::Vector3d(xyz[i], xyz[i + 1], xyz[i + 2]);
    for (int k = 0; k < 3; ++k) xyz[i + k] = static_cast<float>(p[k]);
  }
}

}  // namespace pagc::align
