#include "panorama/output/layout_overlay.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "panorama/output/png_file.h"

namespace pagc::output {

namespace {

cv::Scalar bgr(const std::array<uint8_t, 3>& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

// Continuous coordinate → pixel; far-off values are limited so the int conversion is safe
// (cv::line clips what lies outside).
int to_pixel(double v, int size) {
  const double lim = 4.0 * std::max(size, 1) + 16.0;
  return static_cast<int>(std::lround(std::clamp(v, -lim, lim)));
}

cv::Mat draw(const RgbImage& image, const LayoutColumns& c, const geometry::CornerLayout* corners,
             const LayoutOverlayOptions& o, const std::string& path) {
  const std::string label = path.empty() ? "layout overlay" : "layout overlay '" + path + "'";
  require_layout_columns(c, "layout overlay", path);
  cv::Mat out = bgr_mat_from_rgb(image, "layout overlay", path);
  if (o.thickness < 0) throw Error(ErrorKind::InvalidArgument, label + ": thickness must be >= 0");
  if (corners && (corners->width <= 0 || corners->height <= 0))
    throw Error(ErrorKind::InvalidArgument, label + ": the corner layout's grid must be > 0 in both sides");
  const int Wi = image.width, Hi = image.height, Wl = c.width();
  const int thick = o.thickness > 0 ? o.thickness : std::max(1, static_cast<int>(std::lround(Hi / 256.0)));

  if (corners) {
    for (const auto& k : corners->corners) {
      if (!std::isfinite(k.x) || !std::isfinite(k.y_ceil) || !std::isfinite(k.y_floor)) continue;
      const int x = to_pixel(geometry::column_of(geometry::longitude(k.x, corners->width), Wi), Wi);
      const int y0 = to_pixel(geometry::row_of(geometry::latitude(k.y_ceil, corners->height), Hi), Hi);
      const int y1 = to_pixel(geometry::row_of(geometry::latitude(k.y_floor, corners->height), Hi), Hi);
      cv::line(out, {x, y0}, {x, y1}, bgr(o.corner_rgb), thick, cv::LINE_8);
    }
  }
  auto boundary = [&](const std::vector<float>& phi, const std::array<uint8_t, 3>& rgb) {
    std::vector<cv::Point> pts(Wl);
    std::vector<bool> ok(Wl);
    for (int x = 0; x < Wl; ++x) {
      ok[x] = std::isfinite(phi[x]);
      if (!ok[x]) continue;
      pts[x] = {to_pixel(geometry::column_of(geometry::longitude(x, Wl), Wi), Wi),
                to_pixel(geometry::row_of(phi[x], Hi), Hi)};
    }
    for (int x = 0; x < Wl; ++x) {
      if (!ok[x]) continue;
      const bool next = x + 1 < Wl && ok[x + 1];
      cv::line(out, pts[x], next ? pts[x + 1] : pts[x], bgr(rgb), thick, cv::LINE_8);
    }
  };
  boundary(c.phi_ceil, o.ceiling_rgb);
  boundary(c.phi_floor, o.floor_rgb);
  return out;
}

}  // namespace

RgbImage draw_layout_overlay(const RgbImage& image, const LayoutColumns& columns,
                             const geometry::CornerLayout* corners, const LayoutOverlayOptions& options) {
  return rgb_from_bgr_mat(draw(image, columns, corners, options, ""));
}

void write_layout_overlay_png(const std::string& path, const RgbImage& image, const LayoutColumns& columns,
                              const geometry::CornerLayout* corners, const LayoutOverlayOptions& options) {
  write_png(path, draw(image, columns, corners, options, path));
}

}  // namespace pagc::output
