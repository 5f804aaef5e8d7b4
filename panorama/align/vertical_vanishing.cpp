#include "panorama/align/vertical_vanishing.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::align {

namespace {

constexpr double kDeg = geometry::kPi / 180.0;
constexpr int kPad = 2;  // wrap/replicate border around the grey panorama for remap

struct Segment {
  Eigen::Vector3d normal;  // of its great circle, photo frame
  double weight;           // angular length, radians
};

// View frame (x right, y down, z forward) → photo frame: a turn about y by the heading.
Eigen::Matrix3d view_rotation(double heading) {
  const double c = std::cos(heading), s = std::sin(heading);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

cv::Mat padded_grey(const RgbImage& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
  cv::Mat grey, wrapped, padded;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::copyMakeBorder(grey, wrapped, 0, 0, kPad, kPad, cv::BORDER_WRAP);
  cv::copyMakeBorder(wrapped, padded, kPad, kPad, 0, 0, cv::BORDER_REPLICATE);
  return padded;
}

bool inside_rows(const Eigen::Vector3d& d, int h, const VanishingOptions& o) {
  double th = 0, ph = 0;
  geometry::direction_to_angles(d, &th, &ph);
  const double row = geometry::row_of(ph, h);
  return row >= o.valid_row_begin + 1.0 && row <= o.valid_row_end - 2.0;  // a pixel of margin
}

std::vector<Segment> detect_segments(const RgbImage& pano, const VanishingOptions& o, int size, int* detected) {
  const cv::Mat grey = padded_grey(pano);
  const int w = pano.width, h = pano.height;
  const double f = 0.5 * size / std::tan(0.5 * o.view_fov_deg * kDeg);
  const double c = 0.5 * (size - 1);
  const auto ray = [&](double u, double v) { return Eigen::Vector3d((u - c) / f, (v - c) / f, 1.0).normalized(); };
  cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector(cv::LSD_REFINE_STD);
  std::vector<Segment> out;
  *detected = 0;
  cv::Mat map_x(size, size, CV_32F), map_y(size, size, CV_32F), view;
  for (int k = 0; k < o.views; ++k) {
    const Eigen::Matrix3d r = view_rotation(2.0 * geometry::kPi * k / o.views);
    for (int v = 0; v < size; ++v)
      for (int u = 0; u < size; ++u) {
        double th = 0, ph = 0;
        geometry::direction_to_angles(r * ray(u, v), &th, &ph);
        map_x.at<float>(v, u) = static_cast<float>(geometry::column_of(th, w) + kPad);
        map_y.at<float>(v, u) = static_cast<float>(geometry::row_of(ph, h) + kPad);
      }
    cv::remap(grey, view, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    std::vector<cv::Vec4f> lines;
    lsd->detect(view, lines);
    for (const auto& l : lines) {
      if (std::hypot(l[2] - l[0], l[3] - l[1]) < o.min_length_frac * size) continue;
      ++*detected;
      const Eigen::Vector3d a = r * ray(l[0], l[1]), b = r * ray(l[2], l[3]);
      if (o.valid_row_end > o.valid_row_begin && !(inside_rows(a, h, o) && inside_rows(b, h, o))) continue;
      const Eigen::Vector3d n = a.cross(b);
      if (n.norm() < 1e-9) continue;
      out.push_back({n.normalized(), std::atan2(n.norm(), a.dot(b))});
    }
  }
  return out;
}

double vote_weight(const std::vector<Segment>& segs, const Eigen::Vector3d& v, double sin_tol) {
  double s = 0;
  for (const auto& g : segs)
    if (std::abs(g.normal.dot(v)) < sin_tol) s += g.weight;
  return s;
}

// Weighted least squares: the direction most orthogonal to the inliers' normals.
Eigen::Vector3d refine(const std::vector<Segment>& segs, const Eigen::Vector3d& v0, double sin_tol, int* inliers) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  *inliers = 0;
  for (const auto& g : segs)
    if (std::abs(g.normal.dot(v0)) < sin_tol) {
      m += g.weight * g.normal * g.normal.transpose();
      ++*inliers;
    }
  if (*inliers < 2) return v0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
  Eigen::Vector3d v = es.eigenvectors().col(0);  // eigenvalues ascending
  return v.dot(v0) < 0 ? -v : v;
}

}  // namespace

VerticalEstimate estimate_vertical(const RgbImage& pano, const VanishingOptions& o) {
  if (pano.width < 8 || pano.height < 4 || pano.rgb.size() != 3 * static_cast<size_t>(pano.width) * pano.height)
    throw Error(ErrorKind::InvalidArgument, "vertical vanishing point: the panorama's RGB buffer does not match its size");
  if (o.views < 1 || o.view_fov_deg <= 0 || o.view_fov_deg >= 170 || o.max_tilt_deg <= 0 || o.max_tilt_deg >= 90 ||
      o.inlier_deg <= 0 || o.min_segments < 2)
    throw Error(ErrorKind::InvalidArgument, "vertical vanishing point: options out of range");
  const int size = o.view_size > 0 ? o.view_size : std::clamp(pano.width / 4, 96, 640);
  VerticalEstimate est;
  const std::vector<Segment> all = detect_segments(pano, o, size, &est.detected);

  // Near-vertical: the great circle passes within max_tilt of the image's own vertical.
  const Eigen::Vector3d prior(0, 1, 0);
  const double sin_tilt = std::sin(o.max_tilt_deg * kDeg);
  std::vector<Segment> cand;
  for (const auto& s : all)
    if (std::abs(s.normal.dot(prior)) < sin_tilt) cand.push_back(s);
  est.candidates = static_cast<int>(cand.size());
  if (est.candidates < o.min_segments) {
    est.note = std::to_string(est.candidates) + " near-vertical line segments (of " + std::to_string(est.detected) +
               " detected); at least " + std::to_string(o.min_segments) + " are needed";
    return est;
  }

  const double sin_in = std::sin(o.inlier_deg * kDeg);
  std::mt19937 rng(20261215u);
  std::uniform_int_distribution<size_t> pick(0, cand.size() - 1);
  Eigen::Vector3d best = prior;
  double best_score = -1;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const size_t i = pick(rng), j = pick(rng);
    Eigen::Vector3d v = cand[i].normal.cross(cand[j].normal);
    if (v.norm() < std::sin(2.0 * kDeg)) continue;  // near-parallel circles fix no direction
    v.normalize();
    if (v.y() < 0) v = -v;
    if (v.dot(prior) < std::cos(o.max_tilt_deg * kDeg)) continue;
    const double score = vote_weight(cand, v, sin_in);
    if (score > best_score) {
      best_score = score;
      best = v;
    }
  }
  if (best_score < 0) {
    est.note = "the near-vertical line segments are all parallel; no vanishing point";
    return est;
  }
  // Least squares, first with a wider band (the RANSAC direction is only as good as one pair).
  int inliers = 0;
  Eigen::Vector3d v = refine(cand, best, 2.0 * sin_in, &inliers);
  for (int pass = 0; pass < 3; ++pass) v = refine(cand, v, sin_in, &inliers);
  if (v.y() < 0) v = -v;
  double sw = 0, se = 0;
  for (const auto& g : cand) {
    const double e = std::abs(g.normal.dot(v));
    if (e < sin_in) {
      sw += g.weight;
      se += g.weight * std::pow(std::asin(e), 2);
    }
  }
  est.segments = inliers;
  est.residual_deg = sw > 0 ? std::sqrt(se / sw) / kDeg : 0.0;
  if (inliers < o.min_segments) {
    est.note = std::to_string(inliers) + " line segments agree on a vertical direction; at least " +
               std::to_string(o.min_segments) + " are needed";
    return est;
  }
  est.found = true;
  est.down = v.normalized();
  return est;
}

}  // namespace pagc::align
