#include "panorama/align/photo_layout.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "panorama/output/layout_overlay.h"

namespace pagc::align {

namespace {

constexpr int kEdgeSteps = 32;  // points along a corner's wall–wall edge

Eigen::Vector2d to_photo(const Eigen::Matrix3d& back, double theta, double phi, int w, int h) {
  double th = 0, ph = 0;
  geometry::direction_to_angles(back * geometry::ray_direction(theta, phi), &th, &ph);
  return {geometry::column_of(th, w), geometry::row_of(ph, h)};
}

// Consecutive points farther apart than half the width cross the seam: cut there.
std::vector<Polyline> cut_polylines(const std::vector<Eigen::Vector2d>& pts, int w) {
  std::vector<Polyline> out;
  Polyline cur;
  for (const auto& p : pts) {
    const bool ok = std::isfinite(p.x()) && std::isfinite(p.y());
    if (!ok || (!cur.empty() && std::abs(p.x() - cur.back().x()) > 0.5 * w)) {
      if (cur.size() > 1) out.push_back(cur);
      cur.clear();
    }
    if (ok) cur.push_back(p);
  }
  if (cur.size() > 1) out.push_back(cur);
  return out;
}

nlohmann::ordered_json point_json(const Eigen::Vector2d& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return nullptr;
  return nlohmann::ordered_json::array({static_cast<float>(p.x()), static_cast<float>(p.y())});
}

}  // namespace

PhotoLayout map_layout_to_photo(const output::LayoutColumns& up, const geometry::CornerLayout* corners,
                                const Eigen::Matrix3d& rot, int w, int h) {
  output::require_layout_columns(up, "layout", "(aligned)");
  if (w < 2 || h < 1) throw Error(ErrorKind::InvalidArgument, "photo layout: bad photo size");
  const Eigen::Matrix3d back = rot.transpose();
  const int wl = up.width();
  PhotoLayout out;
  out.width = w;
  out.height = h;
  const Eigen::Vector2d nan(NAN, NAN);
  for (int x = 0; x < wl; ++x) {
    const double th = geometry::longitude(x, wl);
    const double pc = up.phi_ceil[x], pf = up.phi_floor[x];
    out.ceiling_points.push_back(std::isfinite(pc) ? to_photo(back, th, pc, w, h) : nan);
    out.floor_points.push_back(std::isfinite(pf) ? to_photo(back, th, pf, w, h) : nan);
  }
  out.ceiling = cut_polylines(out.ceiling_points, w);
  out.floor = cut_polylines(out.floor_points, w);
  if (corners) {
    for (const auto& c : corners->corners) {
      const double th = geometry::longitude(c.x, corners->width);
      const double pc = geometry::latitude(c.y_ceil, corners->height), pf = geometry::latitude(c.y_floor, corners->height);
      PhotoCorner pcn;
      pcn.ceiling = to_photo(back, th, pc, w, h);
      pcn.floor = to_photo(back, th, pf, w, h);
      for (int k = 0; k <= kEdgeSteps; ++k)
        pcn.edge.push_back(to_photo(back, th, pc + (pf - pc) * k / kEdgeSteps, w, h));
      out.corners.push_back(pcn);
    }
  }
  return out;
}

nlohmann::ordered_json photo_layout_json(const PhotoLayout& l, const Alignment& a) {
  using ojson = nlohmann::ordered_json;
  ojson j;
  j["note"] = "the layout decoded on the upright panorama, mapped into this photo's pixels (index coordinates, "
              "pixel i's centre at i); the top-level uv, columns and decode refer to the upright grid";
  j["width"] = l.width;
  j["height"] = l.height;
  j["source"] = a.source;
  ojson rot = ojson::array();
  for (int i = 0; i < 3; ++i) rot.push_back({a.rotation(i, 0), a.rotation(i, 1), a.rotation(i, 2)});
  j["rotation_photo_to_upright"] = rot;
  ojson uv = ojson::array(), px = ojson::array();
  for (const auto& c : l.corners) {
    uv.push_back({static_cast<float>(c.ceiling.x() / l.width), static_cast<float>(c.ceiling.y() / l.height)});
    uv.push_back({static_cast<float>(c.floor.x() / l.width), static_cast<float>(c.floor.y() / l.height)});
    px.push_back({static_cast<float>(c.ceiling.x()), static_cast<float>(c.ceiling.y()), static_cast<float>(c.floor.x()),
                  static_cast<float>(c.floor.y())});
  }
  if (!l.corners.empty()) {
    j["uv"] = uv;
    j["corners_px"] = px;
  }
  ojson cb = ojson::array(), fb = ojson::array();
  for (const auto& p : l.ceiling_points) cb.push_back(point_json(p));
  for (const auto& p : l.floor_points) fb.push_back(point_json(p));
  j["ceil_boundary_px"] = cb;
  j["floor_boundary_px"] = fb;
  return j;
}

RgbImage draw_photo_layout_overlay(const RgbImage& photo, const PhotoLayout& l) {
  if (photo.width != l.width || photo.height != l.height)
    throw Error(ErrorKind::InvalidArgument, "photo layout overlay: the layout was mapped for another image size");
  const output::LayoutOverlayOptions style;
  const int thick = std::max(1, static_cast<int>(std::lround(photo.height / 256.0)));
  cv::Mat rgb(photo.height, photo.width, CV_8UC3);
  std::copy(photo.rgb.begin(), photo.rgb.end(), rgb.data);
  const auto draw = [&](const Polyline& line, const std::array<uint8_t, 3>& c) {
    std::vector<cv::Point> pts;
    for (const auto& p : line) pts.emplace_back(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    cv::polylines(rgb, pts, false, cv::Scalar(c[0], c[1], c[2]), thick, cv::LINE_8);
  };
  for (const auto& c : l.corners)
    for (const auto& piece : cut_polylines(c.edge, l.width)) draw(piece, style.corner_rgb);
  for (const auto& p : l.ceiling) draw(p, style.ceiling_rgb);
  for (const auto& p : l.floor) draw(p, style.floor_rgb);
  RgbImage out = photo;
  std::copy(rgb.data, rgb.data + out.rgb.size(), out.rgb.begin());
  return out;
}

}  // namespace pagc::align
