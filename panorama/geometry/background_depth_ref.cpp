#include "panorama/geometry/background_depth_ref.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "panorama/geometry/height_ratio.h"
#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class T>
struct PixelView {
  const BackgroundDepthInputs<T>& in;
  size_t idx(int y, int x) const { return static_cast<size_t>(y) * in.width + x; }
  double depth(int y, int x) const { return static_cast<double>(in.depth[idx(y, x)]); }
  bool background(int y, int x) const { return !in.z_bg || in.z_bg[idx(y, x)] > T(0); }
  bool irregular(int y, int x) const { return in.z_ir && in.z_ir[idx(y, x)] > T(0); }
  // The pixel may be sampled for a height: regular background with a usable depth.
  bool usable(int y, int x) const {
    const double d = depth(y, x);
    return background(y, x) && !irregular(y, x) && std::isfinite(d) && d > 0.0;
  }
};

double aggregate(const std::vector<double>& v, HeightAggregate a) {
  if (a == HeightAggregate::TrimmedMean) return trimmed_mean(v);
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::optional<double> finite_or_empty(const std::optional<double>& v) {
  if (v && std::isfinite(*v)) return v;
  return std::nullopt;
}

}  // namespace

template <class T>
BackgroundDepthResult compute_background_depth(const BackgroundDepthInputs<T>& in,
                                               const BackgroundDepthOptions& opt) {
  const int W = in.width, H = in.height;
  if (W <= 0 || H <= 0)
    throw Error(ErrorKind::InvalidArgument, "compute_background_depth: width and height must be > 0");
  if (!in.phi_ceil || !in.phi_floor || !in.depth)
    throw Error(ErrorKind::InvalidArgument,
                "compute_background_depth: phi_ceil, phi_floor and depth are required");
  if (opt.min_valid_columns < 1)
    throw Error(ErrorKind::InvalidArgument, "compute_background_depth: min_valid_columns must be >= 1");

  const PixelView<T> px{in};
  const TrigTables trig = make_trig_tables(W, H);
  BackgroundDepthResult r;
  r.width = W;
  r.height = H;
  r.polygon_mode = in.wall_range_unit != nullptr;
  r.h_pose = finite_or_empty(in.h_pose);
  r.h_u_pose = finite_or_empty(in.h_u_pose);

  // (1) clamp, (2) κ
  std::vector<double> pc(W), pf(W);
  for (int x = 0; x < W; ++x) {
    pc[x] = static_cast<double>(in.phi_ceil[x]);
    pf[x] = static_cast<double>(in.phi_floor[x]);
  }
  if (in.kappa_override && std::isfinite(*in.kappa_override) && *in.kappa_override > 0.0)
    r.kappa = *in.kappa_override;
  else if (const auto ratio = height_ratio_from_boundaries(pc.data(), pf.data(), W, H))
    r.kappa = ratio->kappa;
  r.phi_ceil.resize(W);
  r.phi_floor.resize(W);
  for (int x = 0; x < W; ++x) {
    r.phi_ceil[x] = clamp_ceiling_latitude(pc[x], H);
    r.phi_floor[x] = clamp_floor_latitude(pf[x], H);
  }

  // (3)–(4) column validity and per-column heights
  const bool depth_ceiling = opt.ceiling == CeilingMode::DepthBased;
  const bool e1 = opt.estimator == HeightEstimator::BoundaryPixel;
  int y_up, y_lo;
  horizon_rows(H, &y_up, &y_lo);
  r.column_valid.assign(W, 0);
  r.column_height.assign(W, kNaN);
  r.column_ceiling.assign(W, kNaN);
  std::vector<double> hs, hus;
  for (int x = 0; x < W; ++x) {
    const double f = pf[x], c = pc[x];
    if (!(std::isfinite(f) && f >= floor_latitude_min(H) && f <= floor_latitude_max(H))) continue;
    const int y_b = static_cast<int>(std::floor(row_of(f, H))) + 1;
    if (y_b > H - 1 || y_b < 0) continue;
    if (!px.usable(y_up, x) || !px.usable(y_lo, x)) continue;
    if (e1 && !px.usable(y_b, x)) continue;
    int y_a = -1;
    if (depth_ceiling) {
      if (!(std::isfinite(c) && c >= ceiling_latitude_min(H) && c <= ceiling_latitude_max(H)))
        continue;
      y_a = static_cast<int>(std::ceil(row_of(c, H))) - 1;
      if (y_a < 0 || y_a > H - 1) continue;
      if (e1 && !px.usable(y_a, x)) continue;
    }
    const double rho_hat = 0.5 * (px.depth(y_up, x) * trig.cos_phi[y_up] +
                                  px.depth(y_lo, x) * trig.cos_phi[y_lo]);
    const double h = e1 ? px.depth(y_b, x) * trig.sin_phi[y_b] : rho_hat * std::tan(f);
    r.column_valid[x] = 1;
    r.column_height[x] = h;
    hs.push_back(h);
    if (depth_ceiling) {
      const double hu = e1 ? -px.depth(y_a, x) * trig.sin_phi[y_a] : rho_hat * std::tan(-c);
      r.column_ceiling[x] = hu;
      hus.push_back(hu);
    }
  }
  r.valid_columns = static_cast<int>(hs.size());
  const bool enough = r.valid_columns >= opt.min_valid_columns;

  // (5) camera height
  if (enough) r.h_geo = aggregate(hs, opt.aggregate);
  if (r.h_pose && r.h_geo) {
    r.h_c = 0.5 * (*r.h_pose + *r.h_geo);
    r.height_source = HeightSource::Fused;
  } else if (r.h_pose) {
    r.h_c = *r.h_pose;
    r.height_source = HeightSource::PoseOnly;
  } else if (r.h_geo) {
    r.h_c = *r.h_geo;
    r.height_source = HeightSource::GeometryOnly;
  } else {
    r.h_c = kNaN;
  }
  if (std::isfinite(r.h_c)) r.h_c = std::clamp(r.h_c, opt.height_min, opt.height_max);

  // (6) ceiling distance
  r.h_u = kNaN;
  if (depth_ceiling && enough) {
    r.h_u_geo = aggregate(hus, opt.aggregate);
    r.h_u = *r.h_u_geo;
    r.ceiling_source = CeilingSource::Depth;
  } else if (r.kappa && std::isfinite(r.h_c)) {
    r.h_u = *r.kappa * r.h_c;
    r.ceiling_source = CeilingSource::Kappa;
  } else if (r.h_u_pose) {
    r.h_u = *r.h_u_pose;
    r.ceiling_source = CeilingSource::Pose;
  }
  if (std::isfinite(r.h_u)) r.h_u = std::clamp(r.h_u, opt.height_min, opt.height_max);
  r.layout_valid = std::isfinite(r.h_c) && std::isfinite(r.h_u);

  // (7) wall range, per-column ceiling
  r.rho.assign(W, kInf);
  r.ceiling_used.assign(W, r.h_u);
  std::vector<uint8_t> column_usable(W, 0);
  if (r.layout_valid) {
    for (int x = 0; x < W; ++x) {
      double rho;
      if (in.wall_range_unit) rho = r.h_c * in.wall_range_unit[x];
      else if (opt.wall_range == WallRangeSource::Ceiling) rho = r.h_u / std::tan(-r.phi_ceil[x]);
      else rho = r.h_c / std::tan(r.phi_floor[x]);
      if (std::isfinite(rho) && rho > 0.0 && rho <= opt.rho_max) {
        r.rho[x] = rho;
        column_usable[x] = 1;
        if (opt.ceiling == CeilingMode::PerColumn) r.ceiling_used[x] = rho * std::tan(-r.phi_ceil[x]);
      }
    }
  }

  // (8)–(10) per pixel
  const size_t n = static_cast<size_t>(W) * H;
  r.background_depth.resize(n);
  r.background_valid.assign(n, 0);
  r.label.assign(n, SurfaceLabel::Wall);
  r.weight.assign(n, 0.0);
  r.fused_depth.resize(n);
  for (int y = 0; y < H; ++y) {
    const double s = trig.sin_phi[y], c = trig.cos_phi[y];
    for (int x = 0; x < W; ++x) {
      const size_t i = px.idx(y, x);
      const double dp = px.depth(y, x);
      double db = dp;
      bool valid = false;
      if (column_usable[x]) {
        SurfaceLabel l;
        const double d = prism_pixel_depth(r.rho[x], r.h_c, r.ceiling_used[x], s, c, &l);
        r.label[i] = l;
        if (std::isfinite(d) && d <= opt.depth_max) {
          db = d;
          valid = true;
        }
      }
      double w = 0.0;
      if (valid) {
        const double s_bg = in.z_bg ? sigmoid(static_cast<double>(in.z_bg[i])) : 1.0;
        w = px.irregular(y, x) ? 0.0 : opt.w_max * s_bg;
      }
      r.background_valid[i] = valid ? 1 : 0;
      r.background_depth[i] = db;
      r.weight[i] = w;
      r.fused_depth[i] = w * db + (1.0 - w) * dp;
    }
  }
  return r;
}

template <class T>
ManhattanBackgroundDepth compute_background_depth_manhattan(const BackgroundDepthInputs<T>& in,
                                                            const BackgroundDepthOptions& opt,
                                                            const LayoutDecodeOptions& decode) {
  if (!in.corner_logit || !in.phi_ceil || !in.phi_floor)
    throw Error(ErrorKind::InvalidArgument,
                "manhattan background depth needs corner_logit, phi_ceil and phi_floor");
  const int W = in.width;
  std::vector<double> cl(W), pc(W), pf(W);
  for (int x = 0; x < W; ++x) {
    cl[x] = static_cast<double>(in.corner_logit[x]);
    pc[x] = static_cast<double>(in.phi_ceil[x]);
    pf[x] = static_cast<double>(in.phi_floor[x]);
  }
  ManhattanBackgroundDepth out;
  out.layout = decode_manhattan_layout(cl.data(), pc.data(), pf.data(), W, in.height, decode);
  BackgroundDepthInputs<T> local = in;
  std::vector<double> rho_unit;
  if (out.layout.valid) {
    rho_unit = wall_range_per_column(out.layout.plan_unit, W);
    local.wall_range_unit = rho_unit.data();
    if (!local.kappa_override) local.kappa_override = out.layout.ratio.kappa;
    out.used_polygon = true;
  } else {
    local.wall_range_unit = nullptr;
  }
  out.result = compute_background_depth(local, opt);
  return out;
}

template BackgroundDepthResult compute_background_depth<float>(const BackgroundDepthInputs<float>&,
                                                              const BackgroundDepthOptions&);
template BackgroundDepthResult compute_background_depth<double>(
    const BackgroundDepthInputs<double>&, const BackgroundDepthOptions&);
template ManhattanBackgroundDepth compute_background_depth_manhattan<float>(
    const BackgroundDepthInputs<float>&, const BackgroundDepthOptions&, const LayoutDecodeOptions&);
template ManhattanBackgroundDepth compute_background_depth_manhattan<double>(
    const BackgroundDepthInputs<double>&, const BackgroundDepthOptions&, const LayoutDecodeOptions&);

}  // namespace pagc::geometry
