#include "panorama/geometry/layout_decode.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "base/error.h"
#include "panorama/geometry/polygon_intersection.h"

namespace pagc::geometry {
namespace {

struct Projected {
  std::vector<double> x_pp, y_pp;
  double yaw = 0.0;  // the points are the ceiling's rotated by −yaw (walls axis-aligned)
};

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Projected rotated(const Projected& p, double yaw) {
  Projected r = p;
  r.yaw = yaw;
  for (size_t x = 0; x < p.x_pp.size(); ++x) {
    const Eigen::Vector2d v = rotate({p.x_pp[x], p.y_pp[x]}, -yaw);
    r.x_pp[x] = v.x();
    r.y_pp[x] = v.y();
  }
  return r;
}

Projected project_ceiling(const std::vector<double>& c0, int width) {
  Projected p;
  p.x_pp.resize(width);
  p.y_pp.resize(width);
  for (int x = 0; x < width; ++x) {
    const double th = longitude(x, width);
    p.x_pp[x] = c0[x] * std::sin(th);
    p.y_pp[x] = -c0[x] * std::cos(th);
  }
  return p;
}

// Column group ids: number of peaks at or before the column; the tail after the last peak is 0.
std::vector<int> group_ids(const std::vector<int>& peaks, int width) {
  std::vector<int> g(width, 0);
  size_t k = 0;
  for (int x = 0; x < width; ++x) {
    while (k < peaks.size() && peaks[k] <= x) ++k;
    g[x] = static_cast<int>(k);
  }
  for (int& v : g)
    if (v == static_cast<int>(peaks.size())) v = 0;
  return g;
}

std::vector<double> group_values(const std::vector<double>& v, const std::vector<int>& gid,
                                 int j) {
  std::vector<double> out;
  for (size_t x = 0; x < v.size(); ++x)
    if (gid[x] == j) out.push_back(v[x]);
  return out;
}

struct Candidate {
  ManhattanWall as[2];  // voted as type 0 and as type 1
  double l1[2];
};

Candidate vote_group(const Projected& pts, const std::vector<int>& gid, int j, double tol,
                     bool quirk) {
  Candidate c;
  const WallVote vx = vote_wall(group_values(pts.x_pp, gid, j), tol, quirk);
  const WallVote vy = vote_wall(group_values(pts.y_pp, gid, j), tol, quirk);
  c.as[0] = {0, vx.value, vx.score, j};
  c.as[1] = {1, vy.value, vy.score, j};
  c.l1[0] = vx.l1;
  c.l1[1] = vy.l1;
  return c;
}

int preferred_type(const Candidate& c) {
  // (score, −l1) lexicographic, type 0 only when strictly better
  if (c.as[0].score != c.as[1].score) return c.as[0].score > c.as[1].score ? 0 : 1;
  return -c.l1[0] > -c.l1[1] ? 0 : 1;
}

// Hit of the ray at θ (floor-plan direction (sin θ, −cos θ) in pp units) with a wall.
bool ray_wall_hit(const ManhattanWall& w, double theta, Eigen::Vector2d* hit) {
  const Eigen::Vector2d d(std::sin(theta), -std::cos(theta));
  const double comp = w.type == 0 ? d.x() : d.y();
  if (std::abs(comp) < 1e-12) return false;
  const double s = w.value / comp;
  if (!(s > 0.0)) return false;
  *hit = s * d;
  return true;
}

std::vector<Eigen::Vector2d> corners_of(const std::vector<ManhattanWall>& walls) {
  std::vector<Eigen::Vector2d> c;
  const size_t n = walls.size();
  for (size_t j = 0; j < n; ++j) {
    const ManhattanWall &a = walls[j], &b = walls[(j + 1) % n];
    if (a.type == 1) c.emplace_back(b.value, a.value);
    else c.emplace_back(a.value, b.value);
  }
  return c;
}

struct Built {
  std::vector<ManhattanWall> walls;
  std::vector<Eigen::Vector2d> corners_pp;
};

Built build_cuboid(const Projected& pts, const std::vector<int>& gid, double tol, bool quirk) {
  std::vector<Candidate> cand;
  for (int j = 0; j < 4; ++j) cand.push_back(vote_group(pts, gid, j, tol, quirk));
  double score[2] = {0.0, 0.0};
  for (int j = 0; j < 4; ++j) {
    const int t = preferred_type(cand[j]);
    score[j % 2] += t == 0 ? cand[j].as[0].score : -cand[j].as[1].score;
  }
  const int even_type = score[1] > score[0] ? 1 : 0;
  Built b;
  for (int j = 0; j < 4; ++j) b.walls.push_back(cand[j].as[(j % 2 == 0) ? even_type : 1 - even_type]);
  b.corners_pp = corners_of(b.walls);
  return b;
}

// Where wall a ends and wall b (same type, so one coordinate) begins near the peak that
// separates them: the split column s that best separates the columns whose ceiling point fits a
// from those that fit b. The step between the walls then runs along the ray between columns
// s−1 and s, so every column sees the wall it was voted for (the peak column alone can fall on
// either side of the true occluding corner).
double step_column(const Projected& pts, const ManhattanWall& a, const ManhattanWall& b, int peak,
                   int radius, int width) {
  const std::vector<double>& v = a.type == 0 ? pts.x_pp : pts.y_pp;
  int best_s = peak, best_cost = -1;
  for (int s = peak - radius + 1; s <= peak + radius; ++s) {
    int cost = 0;
    for (int c = peak - radius; c <= peak + radius; ++c) {
      const double x = v[wrap_column(c, width)];
      const bool fits_a = std::abs(x - a.value) <= std::abs(x - b.value);
      cost += (c < s) != fits_a;
    }
    if (best_cost < 0 || cost < best_cost ||
        (cost == best_cost && std::abs(s - peak) < std::abs(best_s - peak))) {
      best_cost = cost;
      best_s = s;
    }
  }
  return best_s - 0.5;
}

Built build_general(const Projected& pts, const std::vector<int>& gid,
                    const std::vector<int>& peaks, int width, int window, double tol, bool quirk) {
  const int k = static_cast<int>(peaks.size());
  std::vector<Candidate> cand;
  std::vector<ManhattanWall> walls;
  for (int j = 0; j < k; ++j) {
    cand.push_back(vote_group(pts, gid, j, tol, quirk));
    walls.push_back(cand[j].as[preferred_type(cand[j])]);
  }
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return walls[a].score > walls[b].score; });
  std::vector<bool> fixed(k, false);
  for (int i : order) {
    const int p = (i + k - 1) % k, n = (i + 1) % k;
    if (k >= 3 && fixed[p] && fixed[n] && walls[p].type == walls[i].type &&
        walls[n].type == walls[i].type)
      walls[i] = cand[i].as[1 - walls[i].type];  // three in a row: the middle one is wrong
    fixed[i] = true;
  }
  Built b;
  for (int j = 0; j < k; ++j) {
    b.walls.push_back(walls[j]);
    const ManhattanWall& nxt = walls[(j + 1) % k];
    if (k > 1 && walls[j].type == nxt.type) {
      // Wall j ends and wall j+1 starts near peaks[j]; the step between them runs along the
      // ray of the split, from the nearer (occluding) of its two hits.
      const int gap = wrap_column(peaks[(j + 1) % k] - peaks[j], width);
      const int prev_gap = wrap_column(peaks[j] - peaks[(j + k - 1) % k], width);
      const int radius = std::max(1, std::min({window / 2, gap / 2, prev_gap / 2}));
      const double th = longitude(step_column(pts, walls[j], nxt, peaks[j], radius, width), width) - pts.yaw;
      Eigen::Vector2d ha, hb;
      const bool oka = ray_wall_hit(walls[j], th, &ha), okb = ray_wall_hit(nxt, th, &hb);
      Eigen::Vector2d h;
      if (oka && okb) h = ha.norm() <= hb.norm() ? ha : hb;
      else if (oka) h = ha;
      else if (okb) h = hb;
      else continue;  // degenerate; the validity check rejects the result
      ManhattanWall w;
      w.type = 1 - walls[j].type;
      w.value = w.type == 0 ? h.x() : h.y();
      w.group = -1;
      b.walls.push_back(w);
    }
  }
  b.corners_pp = corners_of(b.walls);
  return b;
}

bool polygon_ok(const std::vector<Eigen::Vector2d>& c) {
  if (c.size() < 4) return false;
  for (const auto& v : c)
    if (!v.allFinite()) return false;
  return is_simple_polygon(c) && contains_origin(c);
}

void finish(LayoutDecodeResult& r, Built b, double yaw, int width, int height) {
  for (auto& v : b.corners_pp) v = rotate(v, yaw);  // back to the camera's frame
  r.yaw = yaw;
  r.walls = b.walls;
  r.plan_pp = b.corners_pp;
  r.plan_unit.clear();
  const double inv = 1.0 / std::abs(r.ratio.z1);
  for (const auto& v : b.corners_pp) r.plan_unit.emplace_back(v.x() * inv, -v.y() * inv);
  r.corners = CornerLayout{};
  r.corners.width = width;
  r.corners.height = height;
  for (const auto& v : b.corners_pp) {
    const double rho = v.norm();
    const double th = std::atan2(v.x(), -v.y());
    r.corners.corners.push_back({column_of(th, width),
                                 row_of(-std::atan(r.ratio.z0 / rho), height),
                                 row_of(-std::atan(r.ratio.z1 / rho), height)});
  }
  if (!r.corners.corners.empty()) {
    auto it = std::min_element(r.corners.corners.begin(), r.corners.corners.end(),
                               [](const LayoutCorner& a, const LayoutCorner& c) { return a.x < c.x; });
    std::rotate(r.corners.corners.begin(), it, r.corners.corners.end());
  }
  r.valid = polygon_ok(b.corners_pp);
}

}  // namespace

double estimate_room_yaw(const std::vector<double>& x_pp, const std::vector<double>& y_pp, int span) {
  const int w = static_cast<int>(x_pp.size());
  if (w < 4 || static_cast<int>(y_pp.size()) != w)
    throw Error(ErrorKind::InvalidArgument, "estimate_room_yaw: need two equal arrays of at least 4 columns");
  const int k = std::clamp(span, 1, w / 4);
  std::vector<double> beta;  // direction of the boundary through each column, mod 90° below
  for (int x = 0; x < w; ++x) {
    const Eigen::Vector2d a(x_pp[wrap_column(x - k, w)], y_pp[wrap_column(x - k, w)]);
    const Eigen::Vector2d b(x_pp[wrap_column(x + k, w)], y_pp[wrap_column(x + k, w)]);
    if (!a.allFinite() || !b.allFinite()) continue;
    const double ra = a.norm(), rb = b.norm();
    if (!(ra > 0 && rb > 0) || std::max(ra, rb) > 1.5 * std::min(ra, rb)) continue;  // an occlusion step
    const Eigen::Vector2d d = b - a;
    if (d.norm() <= 0) continue;
    beta.push_back(std::atan2(d.y(), d.x()));
  }
  if (beta.empty()) return 0.0;
  // The mean of 4β on the circle (walls at α and α + 90° both map to 4α), then reweighted
  // three times so that corner-straddling and noisy columns (far from the mode) count less.
  double alpha = 0.0, sigma = 0.0;
  for (int it = 0; it < 4; ++it) {
    double sx = 0, sy = 0;
    for (double b : beta) {
      double wgt = 1.0;
      if (it > 0) {
        const double r = std::remainder(4.0 * (b - alpha), 2.0 * M_PI) / 4.0;
        wgt = std::exp(-0.5 * (r / sigma) * (r / sigma));
      }
      sx += wgt * std::cos(4.0 * b);
      sy += wgt * std::sin(4.0 * b);
    }
    if (sx == 0 && sy == 0) return alpha;
    alpha = std::atan2(sy, sx) / 4.0;
    sigma = it == 0 ? 10.0 * M_PI / 180.0 : 5.0 * M_PI / 180.0;
  }
  return alpha;
}

std::vector<int> find_corner_peaks(const std::vector<double>& prob, int window, double min_v,
                                   int keep_top) {
  const int w = static_cast<int>(prob.size());
  if (w == 0 || window < 1) throw Error(ErrorKind::InvalidArgument, "find_corner_peaks: empty");
  const int lo = -(window / 2), hi = window - window / 2 - 1;
  std::vector<int> peaks;
  for (int x = 0; x < w; ++x) {
    double m = prob[x];
    for (int o = lo; o <= hi; ++o) m = std::max(m, prob[wrap_column(x + o, w)]);
    if (prob[x] == m && prob[x] > min_v) peaks.push_back(x);
  }
  if (keep_top > 0 && static_cast<int>(peaks.size()) > keep_top) {
    std::stable_sort(peaks.begin(), peaks.end(),
                     [&](int a, int b) { return prob[a] > prob[b]; });
    peaks.resize(keep_top);
    std::sort(peaks.begin(), peaks.end());
  }
  return peaks;
}

WallVote vote_wall(std::vector<double> v, double tol, bool count_quirk) {
  WallVote out;
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  size_t best_i = 0, best_len = 0;
  for (size_t i = 0, j = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j + 1 < n && v[j + 1] - v[i] <= tol) ++j;
    const size_t len = j - i + 1;
    if (len > best_len) { best_len = len; best_i = i; }
  }
  const bool enough = static_cast<double>(best_len) >= 0.4 * static_cast<double>(n) &&
                      v[best_i + best_len - 1] - v[best_i] <= tol;
  if (!enough || (count_quirk && static_cast<double>(n) < tol)) {
    out.value = median(v);
    out.score = 0.0;
  } else {
    double s = 0.0;
    for (size_t k = best_i; k < best_i + best_len; ++k) s += v[k];
    out.value = s / static_cast<double>(best_len);
    out.score = static_cast<double>(best_len) / static_cast<double>(n);
  }
  double l1 = 0.0;
  for (double x : v) l1 += std::abs(x - out.value);
  out.l1 = l1 / static_cast<double>(n);
  return out;
}

LayoutDecodeResult decode_manhattan_layout(const double* corner_logit, const double* phi_ceil,
                                           const double* phi_floor, int width, int height,
                                           const LayoutDecodeOptions& opt) {
  if (width < 8 || height < 4)
    throw Error(ErrorKind::InvalidArgument, "decode_manhattan_layout: panorama too small");
  LayoutDecodeResult r;
  const auto ratio = height_ratio_from_boundaries(phi_ceil, phi_floor, width, height);
  if (!ratio) {
    r.note = "no finite boundary column";
    return r;
  }
  r.ratio = *ratio;
  std::vector<double> c0(width), prob(width);
  for (int x = 0; x < width; ++x) {
    c0[x] = r.ratio.z0 / std::tan(-clamp_ceiling_latitude(phi_ceil[x], height));
    prob[x] = sigmoid(corner_logit[x]);
  }
  const Projected ceiling = project_ceiling(c0, width);
  const double yaw = opt.align_yaw ? estimate_room_yaw(ceiling.x_pp, ceiling.y_pp, std::max(1, width / 128)) : 0.0;
  const Projected pts = yaw != 0.0 ? rotated(ceiling, yaw) : ceiling;
  const double tol = std::abs(opt.wall_tolerance * r.ratio.z1);
  const int window = static_cast<int>(std::lround(opt.peak_window_fraction * width / 2.0));

  auto run_cuboid = [&]() {
    const std::vector<int> peaks = find_corner_peaks(prob, std::max(window, 1), 0.0, 4);
    if (peaks.size() < 4) {
      r.valid = false;
      r.note += (r.note.empty() ? "" : "; ") + std::string("fewer than 4 corner peaks");
      return;
    }
    r.peaks = peaks;
    r.cuboid = true;
    finish(r, build_cuboid(pts, group_ids(peaks, width), tol, opt.vote_count_quirk), yaw, width,
           height);
    if (!r.valid) r.note += (r.note.empty() ? "" : "; ") + std::string("cuboid polygon invalid");
  };

  if (opt.mode == LayoutDecodeMode::Cuboid) {
    run_cuboid();
    return r;
  }
  const std::vector<int> peaks =
      find_corner_peaks(prob, std::max(window, 1), opt.min_peak_general, 0);
  if (peaks.size() >= 2) {
    r.peaks = peaks;
    finish(r, build_general(pts, group_ids(peaks, width), peaks, width, std::max(window, 2), tol,
                           opt.vote_count_quirk),
           yaw, width, height);
    if (r.valid) return r;
    r.note = "general polygon invalid (self-intersecting, degenerate or camera outside)";
  } else {
    r.note = "fewer than 2 corner peaks above min_v";
  }
  if (opt.fallback_to_cuboid) run_cuboid();
  return r;
}

}  // namespace pagc::geometry
