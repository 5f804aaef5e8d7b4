#include "panorama/resample/partial_panorama.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::resample {
namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

Error bad(const std::string& what) { return Error(ErrorKind::InvalidArgument, "--vfov: " + what); }

std::vector<uint8_t> rows_inside(double half_rad, int grid_height) {
  std::vector<uint8_t> v(grid_height);
  // A row whose centre lies on the edge (to 1e-9 rad) is out on both sides: symmetric whatever
  // the rounding of ±φ.
  for (int y = 0; y < grid_height; ++y)
    v[y] = std::abs(geometry::latitude(y, grid_height)) < half_rad - 1e-9 ? 1 : 0;
  return v;
}

}  // namespace

double PanoramaBand::half_vfov_rad() const { return vfov_deg * geometry::kPi / 360.0; }
double PanoramaBand::band_vfov_deg() const { return 180.0 * rows / canvas_height; }

PanoramaBand plan_panorama_band(int w, int h, double deg) {
  if (!(deg > 0.0 && deg < 180.0)) throw bad(fmt(deg) + " degrees is outside (0, 180)");
  if (w < 8 || h < 1) throw bad("image " + std::to_string(w) + "x" + std::to_string(h) + " is too small");
  if (w % 2 != 0) throw bad("image width " + std::to_string(w) + " is odd; the 2:1 canvas needs an even width");
  const double implied = 360.0 * h / w;  // degrees at square pixels
  if (2 * h > w)
    throw bad("image " + std::to_string(w) + "x" + std::to_string(h) + " is taller than 2:1 (at 360 degrees across it covers " +
              fmt(implied) + " degrees, more than 180)");
  PanoramaBand b;
  b.vfov_deg = deg;
  b.image_width = w;
  b.image_height = h;
  b.canvas_width = w;
  b.canvas_height = w / 2;
  const std::vector<uint8_t> valid = rows_inside(b.half_vfov_rad(), b.canvas_height);
  b.top = static_cast<int>(std::find(valid.begin(), valid.end(), 1) - valid.begin());
  b.rows = static_cast<int>(std::count(valid.begin(), valid.end(), 1));
  if (b.rows < 1) throw bad(fmt(deg) + " degrees covers no row of a " + std::to_string(w) + "-wide panorama");
  if (std::abs(b.rows - h) > std::max(1.0, 0.05 * h))
    throw bad(fmt(deg) + " degrees does not match image " + std::to_string(w) + "x" + std::to_string(h) +
              ", which covers " + fmt(implied) + " degrees at 360 across (square pixels); expected " +
              std::to_string(b.rows) + " rows");
  return b;
}

std::vector<uint8_t> band_row_valid(const PanoramaBand& band, int grid_height) {
  // The band as placed (whole canvas rows), so that the canvas itself gets exactly its rows.
  return rows_inside(band.band_vfov_deg() * geometry::kPi / 360.0, grid_height);
}

RgbImage place_on_canvas(const RgbImage& image, const PanoramaBand& b) {
  if (image.width != b.image_width || image.height != b.image_height)
    throw Error(ErrorKind::InvalidArgument, "place_on_canvas: image " + std::to_string(image.width) + "x" +
                                                std::to_string(image.height) + " is not the planned " +
                                                std::to_string(b.image_width) + "x" + std::to_string(b.image_height));
  cv::Mat src(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat rows = src;
  if (b.rows_resampled()) cv::resize(src, rows, cv::Size(b.image_width, b.rows), 0, 0, cv::INTER_CUBIC);
  cv::Mat canvas;
  cv::copyMakeBorder(rows, canvas, b.top, b.canvas_height - b.top - b.rows, 0, 0, cv::BORDER_REPLICATE);
  RgbImage out;
  out.width = canvas.cols;
  out.height = canvas.rows;
  out.rgb.assign(canvas.data, canvas.data + canvas.total() * 3);
  return out;
}

SampleGrid band_grid(const PanoramaBand& b, int src_width, int src_height) {
  SampleGrid g = scaled_grid(src_width, src_height, b.image_width, b.image_height);
  for (int y = 0; y < b.image_height; ++y) {
    // Image row y sits at canvas row top + (y + ½)·rows/H − ½ (how it was placed), then the
    // canvas (C rows) maps onto the source's rows pixel centre to pixel centre.
    const double canvas_y = b.top + (y + 0.5) * b.rows / b.image_height - 0.5;
    g.src_y[y] = (canvas_y + 0.5) * src_height / b.canvas_height - 0.5;
  }
  return g;
}

std::vector<float> band_to_canvas(const std::vector<float>& values, const PanoramaBand& b, float fill) {
  const int w = b.image_width;
  if (values.size() != size_t(w) * b.image_height)
    throw Error(ErrorKind::InvalidArgument, "band_to_canvas: " + std::to_string(values.size()) + " values for a " +
                                                std::to_string(w) + "x" + std::to_string(b.image_height) + " band");
  std::vector<float> out(size_t(w) * b.canvas_height, fill);
  for (int r = b.top; r < b.top + b.rows; ++r) {
    // The inverse of the placement: canvas row r shows image row (r − top + ½)·H/rows − ½, nearest.
    const int y = std::clamp(static_cast<int>(std::floor((r - b.top + 0.5) * b.image_height / b.rows)), 0,
                             b.image_height - 1);
    std::copy_n(values.data() + size_t(y) * w, w, out.data() + size_t(r) * w);
  }
  return out;
}

}  // namespace pagc::resample
