// GPU PA-BDR + FMG + fusion (ops/room_layout_reduce, ops/background_fusion, composed by
// geometry::BackgroundDepthGpu) against the double-precision CPU reference run on the very same
// float buffers (docs/spec/GEOMETRY.md §4.2 T2), the fallbacks of §3.1/§3.2, the fusion semantics of §5.1,
// random perturbations over awkward sizes, manhattan mode (host ρ), and one-recording use.
//
// Tolerances (fp32 GPU vs fp64 reference on identical inputs):
//  - Discrete decisions that depend on inputs only (column validity, |V|, sources, clamps,
//    boundary rows y_B / y_A) must match exactly: the clip range and per-row latitude bounds are
//    uploaded with directed rounding so float comparisons decide as the double ones.
//  - h(x): one float product with a rounded sin (≤ 1.5 ulp), or ρ̂·tan (≤ 6 ulp): rel ≤ 1e-6.
//  - h_geo, κ, h_c, h_u: pairwise workgroup sums of ≤ 4096 positive terms (≤ (log2 W + W/256)
//    roundings) and two accurate tans per z1 (≤ 3 ulp each): rel ≤ 4e-6.
//  - D_b = min(ρ/cos, h_c/sin, h_u/(−sin)) inherits h_u's error plus ≤ 5 ulp: the spec's T2 bound,
//    max abs ≤ 5e-6 m and rel ≤ 1e-5, on the analytic scenes; rel ≤ 1e-5 everywhere else.
//  - w = w_max/(1 + exp(−z)): the built-in exp is good to (3 + 2|z|) ulp, so |Δw| ≤ 2e-6 for the
//    |z| ≤ 12 used here; D_f then within 2e-6·|D_b − D_p| + 1e-5·|D_b| + 1e-6·|D_p|.
//  - Pixel validity may differ only where the reference D is within 1e-5 (relative) of D_B_MAX.
//  - Where D_b is invalid the GPU must give w = 0, D_b = D_p and D_f = D_p bit for bit.
// Measured on lavapipe (LLVM 15): T2 max abs 1.6e-6 m, max rel 4.3e-7 (BOX); random cases D_b rel
// ≤ 3.1e-7, scalars rel ≤ 2.3e-7, h(x) rel ≤ 7.8e-8, w abs ≤ 1.2e-7, per-column tan ≤ 1.8e-7.
// pagc-portability: the PA-BDR kernels against their reference, on every device configuration
#include <gtest/gtest.h>

#include <deque>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>

#include "engine/recording.h"
#include "ops/elementwise.h"
#include "panorama/geometry/analytic_scenes.h"
#include "network/background_depth_gpu.h"
#include "panorama/geometry/background_depth_ref.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/geometry/room_polygon.h"
#include "device_tensor.h"
#include "test_support.h"

using namespace pagc;
using namespace pagc::geometry;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// One case as the GPU sees it: float buffers.
struct HostCase {
  int H = 0, W = 0;
  std::vector<float> layout;  // W×3: corner logit, φ_c, φ_f
  std::vector<float> depth;   // H×W
  std::optional<std::vector<float>> z_bg, z_ir;
  std::optional<std::array<float, 2>> pose;
  std::optional<HostWallRange> wall;

  size_t at(int y, int x) const { return static_cast<size_t>(y) * W + x; }
  float& phi_ceil(int x) { return layout[3 * x + 1]; }
  float& phi_floor(int x) { return layout[3 * x + 2]; }
};

// An analytic room rendered exactly at H×W: D_p = background depth, exact boundaries, every
// pixel regular background (z_bg = 6, z_ir = −6), no pose.
HostCase scene_case(const AnalyticRoom& room, int W, int H) {
  const PrismDepth truth = render_room_depth(room.plan, room.h_c, room.h_u, W, H);
  const ColumnBoundaries b = render_boundaries(room.plan, room.h_c, room.h_u, W);
  HostCase c;
  c.H = H;
  c.W = W;
  c.layout.resize(3 * static_cast<size_t>(W));
  for (int x = 0; x < W; ++x) {
    c.layout[3 * x] = -2.0f + 0.001f * x;  // not read in raw mode
    c.layout[3 * x + 1] = static_cast<float>(b.phi_ceil[x]);
    c.layout[3 * x + 2] = static_cast<float>(b.phi_floor[x]);
  }
  c.depth.assign(truth.depth.begin(), truth.depth.end());
  c.z_bg = std::vector<float>(c.depth.size(), 6.0f);
  c.z_ir = std::vector<float>(c.depth.size(), -6.0f);
  return c;
}

struct GpuResult {
  std::vector<float> db, w, df, valid;
  BackgroundDepthScalars s;
};

struct CaseTensors {
  GeometryInputs in;
  GeometryOutputs out;
  std::deque<test::DeviceTensor> all;  // owns what in and out view (released with the case)

  CaseTensors(const HostCase& c, BackgroundDepthGpu& geo) {
    const int64_t H = c.H, W = c.W;
    auto keep = [&](test::DeviceTensor t) { return all.emplace_back(std::move(t)).tensor(); };
    in.layout = keep(test::upload({W, 3}, c.layout));
    in.depth = keep(test::upload({H, W}, c.depth));
    if (c.z_bg) in.z_bg = keep(test::upload({H, W}, *c.z_bg));
    if (c.z_ir) in.z_ir = keep(test::upload({H, W}, *c.z_ir));
    if (c.pose) in.pose = keep(test::upload({2}, {(*c.pose)[0], (*c.pose)[1]}));
    if (c.wall) {
      in.host_wall = keep(test::nan_output({BackgroundDepthGpu::host_wall_floats(c.W)}));
      geo.upload_host_wall(test::context(), *in.host_wall, *c.wall);
    }
    out.background_depth = keep(test::nan_output({H, W}));
    out.weight = keep(test::nan_output({H, W}));
    out.fused_depth = keep(test::nan_output({H, W}));
    out.valid = keep(test::nan_output({H, W}));
    out.scalars = keep(test::nan_output({BackgroundDepthGpu::scalars_floats(c.W)}));
  }
  // NaN into every output, so a skipped element shows.
  void refill_nan() const {
    for (const Tensor* t : {&out.background_depth, &out.weight, &out.fused_depth, &out.valid, &out.scalars})
      upload(test::context(), *t, std::vector<float>(t->numel(), kNaN));
  }
  GpuResult read(const BackgroundDepthGpu& geo) const {
    auto& ctx = test::context();
    return {download(ctx, out.background_depth), download(ctx, out.weight), download(ctx, out.fused_depth),
            download(ctx, out.valid), geo.read_scalars(ctx, out.scalars)};
  }
};

GpuResult run_gpu(const HostCase& c, const BackgroundDepthOptions& opt) {
  auto& ctx = test::context();
  BackgroundDepthGpu geo(ctx, opt, c.H, c.W);
  CaseTensors t(c, geo);
  Recording rec(ctx);
  geo.record(rec, t.in, t.out);
  rec.submit();
  return t.read(geo);
}

// The reference on the same floats (a host wall range goes in as the floats the GPU sees).
BackgroundDepthResult run_ref(const HostCase& c, const BackgroundDepthOptions& opt,
                              std::vector<double>* wall_storage) {
  static thread_local std::vector<float> pc, pf, cl;
  pc.resize(c.W);
  pf.resize(c.W);
  cl.resize(c.W);
  for (int x = 0; x < c.W; ++x) {
    cl[x] = c.layout[3 * x];
    pc[x] = c.layout[3 * x + 1];
    pf[x] = c.layout[3 * x + 2];
  }
  BackgroundDepthInputs<float> in;
  in.width = c.W;
  in.height = c.H;
  in.phi_ceil = pc.data();
  in.phi_floor = pf.data();
  in.corner_logit = cl.data();
  in.depth = c.depth.data();
  in.z_bg = c.z_bg ? c.z_bg->data() : nullptr;
  in.z_ir = c.z_ir ? c.z_ir->data() : nullptr;
  if (c.pose) {
    in.h_pose = (*c.pose)[0];
    in.h_u_pose = (*c.pose)[1];
  }
  if (c.wall) {
    if (c.wall->kappa) in.kappa_override = static_cast<double>(static_cast<float>(*c.wall->kappa));
    if (c.wall->mode == HostWallMode::UnitRange) {
      wall_storage->resize(c.W);
      for (int x = 0; x < c.W; ++x) (*wall_storage)[x] = static_cast<float>(c.wall->range[x]);
      in.wall_range_unit = wall_storage->data();
    }
  }
  return compute_background_depth(in, opt);
}

double rel_err(double got, double want) {
  if (std::isnan(got) && std::isnan(want)) return 0;
  if (got == want) return 0;
  return std::abs(got - want) / std::max(std::abs(want), 1e-30);
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool near_or_both_nan(double a, double b, double tol) {
  return (std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= tol;
}

struct Errors {
  double db_abs = 0, db_rel = 0, w_abs = 0, h_rel = 0, col_rel = 0;
  size_t valid_pixels = 0, borderline = 0;
};

constexpr double kScalarRel = 4e-6, kColumnRel = 1e-6, kDepthRel = 1e-5, kDepthAbs = 5e-6, kWeightAbs = 2e-6;

// Compares everything the GPU produced with the reference; returns the measured errors.
Errors compare(const HostCase& c, const BackgroundDepthOptions& opt, const GpuResult& g, const BackgroundDepthResult& r,
               const std::string& what) {
  SCOPED_TRACE(what);
  Errors e;
  const BackgroundDepthScalars& s = g.s;
  EXPECT_EQ(s.valid_columns, r.valid_columns);
  EXPECT_EQ(s.height_source, r.height_source);
  EXPECT_EQ(s.ceiling_source, r.ceiling_source);
  EXPECT_EQ(s.layout_valid, r.layout_valid);
  EXPECT_EQ(s.polygon_mode, r.polygon_mode);
  EXPECT_EQ(s.kappa.has_value(), r.kappa.has_value());
  EXPECT_EQ(s.h_geo.has_value(), r.h_geo.has_value());
  EXPECT_EQ(s.h_u_geo.has_value(), r.h_u_geo.has_value());
  EXPECT_EQ(s.h_pose.has_value(), r.h_pose.has_value());
  EXPECT_EQ(s.h_u_pose.has_value(), r.h_u_pose.has_value());
  EXPECT_EQ(std::isnan(s.h_c), std::isnan(r.h_c));
  EXPECT_EQ(std::isnan(s.h_u), std::isnan(r.h_u));
  auto scalar = [&](const char* name, double got, double want) {
    const double err = rel_err(got, want);
    e.h_rel = std::max(e.h_rel, err);
    EXPECT_LE(err, kScalarRel) << name << " gpu " << got << " ref " << want;
  };
  scalar("h_c", s.h_c, r.h_c);
  scalar("h_u", s.h_u, r.h_u);
  if (s.kappa && r.kappa) scalar("kappa", *s.kappa, *r.kappa);
  if (s.h_geo && r.h_geo) scalar("h_geo", *s.h_geo, *r.h_geo);
  if (s.h_u_geo && r.h_u_geo) scalar("h_u_geo", *s.h_u_geo, *r.h_u_geo);
  if (s.h_pose && r.h_pose) EXPECT_EQ(*s.h_pose, *r.h_pose);
  if (s.h_u_pose && r.h_u_pose) EXPECT_EQ(*s.h_u_pose, *r.h_u_pose);

  int bad_columns = 0;
  for (int x = 0; x < c.W; ++x) {
    const bool ok = s.column_valid[x] == r.column_valid[x] &&
                    std::isnan(s.column_height[x]) == std::isnan(r.column_height[x]) &&
                    std::isnan(s.column_ceiling[x]) == std::isnan(r.column_ceiling[x]) &&
                    std::isinf(s.rho[x]) == std::isinf(r.rho[x]) &&
                    near_or_both_nan(s.phi_ceil[x], r.phi_ceil[x], 2e-7) &&
                    near_or_both_nan(s.phi_floor[x], r.phi_floor[x], 2e-7);
    if (!ok && ++bad_columns <= 5)
      ADD_FAILURE() << "column " << x << ": valid " << int(s.column_valid[x]) << "/" << int(r.column_valid[x])
                    << " rho " << s.rho[x] << "/" << r.rho[x] << " phi_c " << s.phi_ceil[x] << "/" << r.phi_ceil[x];
    if (r.column_valid[x]) {
      e.col_rel = std::max(e.col_rel, rel_err(s.column_height[x], r.column_height[x]));
      if (!std::isnan(r.column_ceiling[x]))
        e.col_rel = std::max(e.col_rel, rel_err(s.column_ceiling[x], r.column_ceiling[x]));
    }
    if (std::isfinite(r.rho[x])) {
      EXPECT_LE(rel_err(s.rho[x], r.rho[x]), kDepthRel) << "rho at column " << x;
      EXPECT_LE(rel_err(s.ceiling_used[x], r.ceiling_used[x]), kDepthRel) << "h_u at column " << x;
    }
  }
  EXPECT_EQ(bad_columns, 0);
  EXPECT_LE(e.col_rel, kColumnRel);

  const size_t n = c.depth.size();
  size_t bad = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool rv = r.background_valid[i] != 0;
    const float gv = g.valid[i];
    const float dp = c.depth[i];
    if (gv != 0.0f && gv != 1.0f) {
      if (++bad <= 5) ADD_FAILURE() << "pixel " << i << ": valid = " << gv;
      continue;
    }
    if ((gv == 1.0f) != rv) {
      // Only where the double D sits on the D_B_MAX threshold.
      const double d = r.background_depth[i];
      const bool border = std::abs(d - opt.depth_max) <= kDepthRel * opt.depth_max ||
                          (rv && std::abs(g.db[i] - opt.depth_max) <= kDepthRel * opt.depth_max);
      if (border) ++e.borderline;
      else if (++bad <= 5) ADD_FAILURE() << "pixel " << i << ": valid gpu " << gv << " ref " << rv << " D " << d;
      continue;
    }
    if (!rv) {
      // Identity blend, bit for bit (a non-finite D_p gives the reference's 0·D_p + 1·D_p).
      const double rdf = r.fused_depth[i];
      const bool df_ok = std::isfinite(dp) ? same_bits(g.df[i], dp)
                                           : (std::isnan(rdf) ? std::isnan(g.df[i]) : g.df[i] == rdf);
      if (!(same_bits(g.db[i], dp) && g.w[i] == 0.0f && df_ok) && ++bad <= 5)
        ADD_FAILURE() << "invalid pixel " << i << ": D_b " << g.db[i] << " w " << g.w[i] << " D_f " << g.df[i]
                      << " D_p " << dp;
      continue;
    }
    ++e.valid_pixels;
    const double want = r.background_depth[i];
    const double abs_err = std::abs(g.db[i] - want);
    e.db_abs = std::max(e.db_abs, abs_err);
    e.db_rel = std::max(e.db_rel, abs_err / want);
    const double w_err = std::abs(g.w[i] - r.weight[i]);
    e.w_abs = std::max(e.w_abs, w_err);
    const double df_tol = kWeightAbs * std::abs(want - dp) + kDepthRel * std::abs(want) + 1e-6 * std::abs(dp) + 1e-12;
    const double df_err = std::abs(g.df[i] - r.fused_depth[i]);
    // A non-finite D_p (which the column test excluded only at sampled pixels) propagates as in
    // the reference: the same NaN or ±inf.
    const bool nan_df = !std::isfinite(r.fused_depth[i]) &&
                        (std::isnan(r.fused_depth[i]) ? std::isnan(g.df[i]) : g.df[i] == r.fused_depth[i]);
    if (!(abs_err <= kDepthRel * want && w_err <= kWeightAbs && (nan_df || df_err <= df_tol)) && ++bad <= 5)
      ADD_FAILURE() << "pixel " << i << ": D_b " << g.db[i] << " vs " << want << ", w " << g.w[i] << " vs "
                    << r.weight[i] << ", D_f " << g.df[i] << " vs " << r.fused_depth[i];
  }
  EXPECT_EQ(bad, 0u);
  // Mismatches at the threshold are a measure-zero accident: a handful at most.
  EXPECT_LE(e.borderline, 8u);
  return e;
}

Errors check_case(const HostCase& c, const BackgroundDepthOptions& opt, const std::string& what) {
  const GpuResult g = run_gpu(c, opt);
  std::vector<double> wall;
  const BackgroundDepthResult r = run_ref(c, opt, &wall);
  return compare(c, opt, g, r, what);
}

// Random perturbations of an analytic room: depth noise, boundary noise, invalid pixels and
// columns, mixed logits, a pose estimate a few cm off.
HostCase perturbed_case(const AnalyticRoom& room, int W, uint32_t seed) {
  const int H = W / 2;
  HostCase c = scene_case(room, W, H);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n01(0.0f, 1.0f);
  std::uniform_int_distribution<int> col(0, W - 1), row(0, H - 1);
  for (float& d : c.depth) d *= 1.0f + 0.01f * n01(rng);
  for (int x = 0; x < W; ++x) {
    c.phi_ceil(x) += 0.01f * n01(rng);
    c.phi_floor(x) += 0.01f * n01(rng);
  }
  for (int k = 0; k < W / 64 + 1; ++k) {
    c.phi_ceil(col(rng)) = kNaN;        // not in κ's sample
    c.phi_floor(col(rng)) = 0.001f;     // below the clip: column invalid, clamped for κ
    c.phi_floor(col(rng)) = 1.7f;       // above the clip
  }
  auto& zb = *c.z_bg;
  auto& zi = *c.z_ir;
  for (size_t i = 0; i < zb.size(); ++i) {
    zb[i] = 2.0f + 3.0f * n01(rng);
    zi[i] = -2.0f + 2.0f * n01(rng);
  }
  for (int k = 0; k < H * W / 200; ++k) {
    const size_t i = c.at(row(rng), col(rng));
    switch (k % 4) {
      case 0: c.depth[i] = kNaN; break;
      case 1: c.depth[i] = 0.0f; break;
      case 2: c.depth[i] = -1.0f; break;
      default: c.depth[i] = std::numeric_limits<float>::infinity(); break;
    }
  }
  c.pose = std::array<float, 2>{static_cast<float>(room.h_c + 0.03), static_cast<float>(room.h_u - 0.02)};
  return c;
}

std::vector<std::pair<std::string, BackgroundDepthOptions>> option_sets() {
  std::vector<std::pair<std::string, BackgroundDepthOptions>> v;
  v.push_back({"default", {}});
  BackgroundDepthOptions o;
  o.estimator = HeightEstimator::Horizon;
  v.push_back({"E2", o});
  o = {};
  o.aggregate = HeightAggregate::TrimmedMean;
  v.push_back({"TM", o});
  o = {};
  o.ceiling = CeilingMode::DepthBased;
  v.push_back({"DepthBased", o});
  o.estimator = HeightEstimator::Horizon;
  o.aggregate = HeightAggregate::TrimmedMean;
  v.push_back({"DepthBased+E2+TM", o});
  o = {};
  o.ceiling = CeilingMode::PerColumn;
  o.wall_range = WallRangeSource::Floor;
  v.push_back({"PerColumn+Floor", o});
  o = {};
  o.w_max = 0.5;
  o.depth_max = 3.0;
  o.min_valid_columns = 40;
  v.push_back({"w_max0.5+depth_max3+Nmin40", o});
  return v;
}

}  // namespace

// T2: GPU float vs CPU double on the analytic scenes at 1024×512: max abs ≤ 5e-6 m, rel ≤ 1e-5.
TEST(BackgroundDepthGpu, T2_AnalyticScenesMatchReference) {
  const std::pair<const char*, AnalyticRoom> scenes[] = {
      {"BOX", box_room()}, {"L", l_room()}, {"BOX_YAW30", box_room_yawed(30.0 * kPi / 180.0)}};
  for (const auto& [name, room] : scenes) {
    for (bool pose : {false, true}) {
      HostCase c = scene_case(room, 1024, 512);
      if (pose) c.pose = std::array<float, 2>{static_cast<float>(room.h_c - 0.04), static_cast<float>(room.h_u)};
      const Errors e = check_case(c, {}, std::string(name) + (pose ? " +pose" : ""));
      EXPECT_LE(e.db_abs, kDepthAbs) << name;
      EXPECT_LE(e.db_rel, kDepthRel) << name;
      EXPECT_EQ(e.valid_pixels, c.depth.size()) << name;  // every pixel of a closed room is valid
      std::printf("[T2] %-9s pose=%d  D_b max abs %.2e m, max rel %.2e; w max abs %.2e; scalars rel %.2e; h(x) rel %.2e\n",
                  name, pose, e.db_abs, e.db_rel, e.w_abs, e.h_rel, e.col_rel);
    }
  }
}

// On exact inputs the GPU recovers the room itself (the reference's T4/T5 values, float-rounded).
TEST(BackgroundDepthGpu, ExactSceneRecoversRoom) {
  const AnalyticRoom box = box_room();
  const HostCase c = scene_case(box, 1024, 512);
  const GpuResult g = run_gpu(c, {});
  EXPECT_EQ(g.s.valid_columns, 1024);
  EXPECT_EQ(g.s.height_source, HeightSource::GeometryOnly);
  EXPECT_EQ(g.s.ceiling_source, CeilingSource::Kappa);
  EXPECT_NEAR(g.s.h_c, 1.5, 1e-6);
  ASSERT_TRUE(g.s.kappa.has_value());
  EXPECT_NEAR(*g.s.kappa, 0.8666666667, 2e-6);
  EXPECT_NEAR(g.s.h_u, 1.3, 4e-6);
  const PrismDepth truth = render_room_depth(box.plan, box.h_c, box.h_u, 1024, 512);
  double m = 0;
  for (size_t i = 0; i < truth.depth.size(); ++i)
    m = std::max(m, std::abs(g.db[i] - truth.depth[i]) / truth.depth[i]);
  EXPECT_LT(m, 1e-5);
  // The spec's sample pixels (§4.1).
  EXPECT_NEAR(g.db[c.at(256, 512)], 3.100029179, 2e-5);
  EXPECT_NEAR(g.db[c.at(100, 256)], 1.593499677, 2e-5);
  EXPECT_NEAR(g.db[c.at(400, 512)], 1.935600990, 2e-5);
}

// Random perturbations of depth, boundaries and logits, over awkward sizes and every option set.
TEST(BackgroundDepthGpu, RandomPerturbationsMatchReference) {
  const AnalyticRoom rooms[] = {box_room(), l_room(), box_room_yawed(0.4)};
  uint32_t seed = 11;
  for (int W : {128, 256, 1024, 2048}) {
    int k = 0;
    for (const auto& [name, opt] : option_sets()) {
      const AnalyticRoom& room = rooms[(k++ + W / 128) % 3];
      const HostCase c = perturbed_case(room, W, seed++);
      const std::string what = std::to_string(W / 2) + "x" + std::to_string(W) + " " + name;
      const Errors e = check_case(c, opt, what);
      std::printf("[random] %-34s valid px %7zu  D_b rel %.2e  w abs %.2e  scalars rel %.2e  border %zu\n",
                  what.c_str(), e.valid_pixels, e.db_rel, e.w_abs, e.h_rel, e.borderline);
      EXPECT_GT(e.valid_pixels, 0u) << what;
      if (HasFailure()) return;
    }
  }
}

// Widths that are no power of two (the percentile sort pads with +inf), an odd height (the
// centre row sits on the horizon: sin φ = 0 up to rounding), and the largest width, 4096 (the
// sort's shared memory at its maximum).
TEST(BackgroundDepthGpu, OddSizesAndMaximumWidth) {
  BackgroundDepthOptions tm;
  tm.aggregate = HeightAggregate::TrimmedMean;
  tm.ceiling = CeilingMode::DepthBased;
  uint32_t seed = 300;
  for (auto [W, H] : {std::pair{1000, 500}, std::pair{1000, 501}, std::pair{132, 67}, std::pair{4096, 256}}) {
    for (const auto& [name, opt] : {std::pair<std::string, BackgroundDepthOptions>{"default", {}}, {"TM+DepthBased", tm}}) {
      HostCase c = perturbed_case(l_room(), W, seed++);
      if (c.H != H) {  // re-render at the odd height with the same kind of perturbation
        HostCase r = scene_case(l_room(), W, H);
        r.pose = c.pose;
        std::mt19937 rng(seed);
        std::normal_distribution<float> n01(0.0f, 1.0f);
        for (float& d : r.depth) d *= 1.0f + 0.01f * n01(rng);
        for (float& v : *r.z_bg) v = 2.0f + 3.0f * n01(rng);
        c = r;
      }
      const std::string what = std::to_string(H) + "x" + std::to_string(W) + " " + name;
      // W = 4096 sorts 4096 keys in shared memory beside the reduction arrays: more than the
      // 16 KiB a device may offer (vulkan-min), where it must be a clear error instead.
      const uint64_t need = 4ull * 4096 + 8ull * 128;
      if (W == 4096 && test::context().caps().max_compute_shared_memory < need) {
        try {
          check_case(c, opt, what);
          ADD_FAILURE() << what << ": ran in " << test::context().caps().max_compute_shared_memory << " bytes of shared memory";
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("bytes of shared memory for W = 4096"), std::string::npos) << e.what();
          std::printf("[sizes] %-24s refused: %s\n", what.c_str(), e.what());
        }
        continue;
      }
      const Errors e = check_case(c, opt, what);
      std::printf("[sizes] %-24s valid px %7zu  D_b rel %.2e  scalars rel %.2e\n", what.c_str(), e.valid_pixels,
                  e.db_rel, e.h_rel);
      EXPECT_GT(e.valid_pixels, 0u) << what;
    }
  }
}

// A channel-major {3, W} layout (strided views with stride 1) gives the token-major result bit
// for bit.
TEST(BackgroundDepthGpu, ChannelMajorLayoutView) {
  auto& ctx = test::context();
  const HostCase c = perturbed_case(box_room(), 256, 21);
  const GpuResult token = run_gpu(c, {});
  BackgroundDepthGpu geo(ctx, {}, c.H, c.W, LayoutView::channel_major(c.W));
  CaseTensors t(c, geo);
  std::vector<float> planar(3 * static_cast<size_t>(c.W));
  for (int x = 0; x < c.W; ++x)
    for (int k = 0; k < 3; ++k) planar[k * c.W + x] = c.layout[3 * x + k];
  upload(ctx, t.in.layout, planar);
  t.in.layout.shape = {3, c.W};
  Recording rec(ctx);
  geo.record(rec, t.in, t.out);
  rec.submit();
  const GpuResult g = t.read(geo);
  for (size_t i = 0; i < c.depth.size(); ++i) ASSERT_TRUE(same_bits(g.df[i], token.df[i])) << i;
  EXPECT_EQ(g.s.h_c, token.s.h_c);
  EXPECT_EQ(g.s.kappa, token.s.kappa);
  EXPECT_THROW(BackgroundDepthGpu(ctx, {}, c.H, c.W, LayoutView{3, 1, 3 * c.W}), Error);  // reaches past 3·W
}

// §3.1 fallbacks: no pose → h_geo; too few valid columns → ĥ_c; neither → no layout, w ≡ 0.
TEST(BackgroundDepthGpu, CameraHeightFallbacks) {
  HostCase c = scene_case(box_room(), 1024, 512);
  // No pose.
  {
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.height_source, HeightSource::GeometryOnly);
    EXPECT_FALSE(g.s.h_pose.has_value());
    check_case(c, {}, "no pose");
  }
  // Fused.
  c.pose = std::array<float, 2>{1.46f, 1.25f};
  {
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.height_source, HeightSource::Fused);
    EXPECT_NEAR(g.s.h_c, 1.48, 1e-6);
    ASSERT_TRUE(g.s.h_u_pose.has_value());
    EXPECT_EQ(*g.s.h_u_pose, 1.25f);  // always reported
  }
  // Only 10 columns keep a regular horizon: 10 < N_min = 16 → ĥ_c exactly.
  for (int x = 10; x < c.W; ++x) (*c.z_ir)[c.at(c.H / 2, x)] = 4.0f;
  {
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.valid_columns, 10);
    EXPECT_FALSE(g.s.h_geo.has_value());
    EXPECT_EQ(g.s.height_source, HeightSource::PoseOnly);
    EXPECT_EQ(g.s.h_c, 1.46f);
    check_case(c, {}, "pose only");
    BackgroundDepthOptions ten;
    ten.min_valid_columns = 10;
    const GpuResult f = run_gpu(c, ten);
    EXPECT_EQ(f.s.height_source, HeightSource::Fused);
    EXPECT_NEAR(f.s.h_c, 1.48, 1e-6);
  }
  // A non-finite pose is no pose.
  c.pose = std::array<float, 2>{kNaN, kNaN};
  {
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.height_source, HeightSource::None);
    EXPECT_FALSE(g.s.h_pose.has_value());
    EXPECT_FALSE(g.s.h_u_pose.has_value());
  }
  // Neither: no layout; the blend is the identity everywhere, bit for bit.
  c.pose.reset();
  {
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.height_source, HeightSource::None);
    EXPECT_FALSE(g.s.layout_valid);
    EXPECT_TRUE(std::isnan(g.s.h_c));
    for (double r : g.s.rho) ASSERT_TRUE(std::isinf(r));
    for (size_t i = 0; i < c.depth.size(); ++i) {
      ASSERT_EQ(g.w[i], 0.0f);
      ASSERT_EQ(g.valid[i], 0.0f);
      ASSERT_TRUE(same_bits(g.db[i], c.depth[i]));
      ASSERT_TRUE(same_bits(g.df[i], c.depth[i]));
    }
    check_case(c, {}, "neither");
  }
}

// §3.2 fallbacks: DepthBased with too few columns → κ·h_c; κ undefined → ĥ_u; neither → invalid.
TEST(BackgroundDepthGpu, CeilingFallbacks) {
  const AnalyticRoom box = box_room();
  HostCase c = scene_case(box, 1024, 512);
  c.pose = std::array<float, 2>{1.5f, 1.3f};
  BackgroundDepthOptions depth_based;
  depth_based.ceiling = CeilingMode::DepthBased;
  {
    const GpuResult g = run_gpu(c, depth_based);
    EXPECT_EQ(g.s.ceiling_source, CeilingSource::Depth);
    EXPECT_NEAR(g.s.h_u, 1.3, 1e-6);
  }
  HostCase few = c;
  std::fill(few.z_ir->begin(), few.z_ir->end(), 4.0f);
  {
    const GpuResult g = run_gpu(few, depth_based);
    EXPECT_EQ(g.s.ceiling_source, CeilingSource::Kappa);
    EXPECT_NEAR(g.s.h_u, 1.3, 4e-6);
    check_case(few, depth_based, "DepthBased too few");
  }
  // No finite boundary: κ undefined, the polygon from the host gives ρ, ĥ_u the ceiling.
  HostCase poly = c;
  for (int x = 0; x < c.W; ++x) poly.phi_ceil(x) = poly.phi_floor(x) = kNaN;
  std::vector<double> unit = wall_range_per_column(box.plan, c.W);
  for (double& v : unit) v /= box.h_c;
  poly.wall = HostWallRange{HostWallMode::UnitRange, unit, std::nullopt};
  {
    const GpuResult g = run_gpu(poly, {});
    EXPECT_FALSE(g.s.kappa.has_value());
    EXPECT_EQ(g.s.ceiling_source, CeilingSource::Pose);
    EXPECT_EQ(g.s.height_source, HeightSource::PoseOnly);
    EXPECT_TRUE(g.s.polygon_mode);
    check_case(poly, {}, "kappa undefined");
  }
  poly.pose = std::array<float, 2>{1.5f, kNaN};
  {
    const GpuResult g = run_gpu(poly, {});
    EXPECT_EQ(g.s.ceiling_source, CeilingSource::None);
    EXPECT_FALSE(g.s.layout_valid);
    check_case(poly, {}, "no ceiling");
  }
}

// §5.1 fusion semantics at single pixels.
TEST(BackgroundDepthGpu, FusionSemantics) {
  HostCase c = scene_case(box_room(), 1024, 512);
  const std::vector<float> truth = c.depth;
  for (int y = 420; y < c.H; ++y)  // below every y_B: h_c stays 1.5
    for (int x = 0; x < c.W; ++x) c.depth[c.at(y, x)] += 0.3f;
  const int x0 = 700;
  (*c.z_bg)[c.at(440, x0)] = 0.0f;   // σ = 0.5
  (*c.z_ir)[c.at(441, x0)] = 0.5f;   // irregular: w = 0
  (*c.z_ir)[c.at(442, x0)] = 0.0f;   // σ(0) = 0.5 is not > 0.5: regular
  (*c.z_bg)[c.at(443, x0)] = -1.0f;
  (*c.z_bg)[c.at(444, x0)] = -3.0f;  // and irregular
  (*c.z_ir)[c.at(444, x0)] = 1.0f;
  const GpuResult g = run_gpu(c, {});
  ASSERT_NEAR(g.s.h_c, 1.5, 1e-6);
  EXPECT_EQ(g.w[c.at(440, x0)], 0.5f);
  EXPECT_EQ(g.w[c.at(441, x0)], 0.0f);
  EXPECT_TRUE(same_bits(g.df[c.at(441, x0)], c.depth[c.at(441, x0)]));
  EXPECT_EQ(g.valid[c.at(441, x0)], 1.0f);  // D_b is valid there, only not used
  EXPECT_NEAR(g.w[c.at(442, x0)], 1.0 / (1.0 + std::exp(-6.0)), 1e-7);
  EXPECT_NEAR(g.w[c.at(443, x0)], 1.0 / (1.0 + std::exp(1.0)), 1e-7);
  EXPECT_EQ(g.w[c.at(444, x0)], 0.0f);
  const size_t i0 = c.at(440, x0);
  EXPECT_NEAR(g.df[i0], 0.5 * truth[i0] + 0.5 * c.depth[i0], 2e-6);
  check_case(c, {}, "fusion");

  BackgroundDepthOptions half;
  half.w_max = 0.5;
  EXPECT_EQ(run_gpu(c, half).w[i0], 0.25f);
  // No masks: w = 1 and D_f = D_b exactly.
  HostCase nomask = c;
  nomask.z_bg.reset();
  nomask.z_ir.reset();
  {
    const GpuResult u = run_gpu(nomask, {});
    for (size_t i = 0; i < c.depth.size(); i += 97) {
      ASSERT_EQ(u.w[i], 1.0f);
      ASSERT_TRUE(same_bits(u.df[i], u.db[i]));
    }
    check_case(nomask, {}, "no masks");
  }
  // Invalid D_b (farther than 2 m): w = 0, D_b = D_p, D_f = D_p bit for bit.
  BackgroundDepthOptions near;
  near.depth_max = 2.0;
  const GpuResult v = run_gpu(c, near);
  size_t invalid = 0;
  for (size_t i = 0; i < c.depth.size(); ++i) {
    ASSERT_TRUE(std::isfinite(v.df[i]));
    if (v.valid[i] == 0.0f) {
      ++invalid;
      ASSERT_EQ(v.w[i], 0.0f);
      ASSERT_TRUE(same_bits(v.db[i], c.depth[i]));
      ASSERT_TRUE(same_bits(v.df[i], c.depth[i]));
    }
  }
  EXPECT_GT(invalid, c.depth.size() / 4);
  check_case(c, near, "depth_max 2");
}

// Column validity rule of §3.1, exactly as the reference decides it.
TEST(BackgroundDepthGpu, ColumnValidityRule) {
  HostCase c = scene_case(box_room(), 1024, 512);
  auto yb = [&](int x) { return static_cast<int>(std::floor(row_of(c.phi_floor(x), c.H))) + 1; };
  auto ya = [&](int x) { return static_cast<int>(std::ceil(row_of(c.phi_ceil(x), c.H))) - 1; };
  (*c.z_bg)[c.at(yb(10), 10)] = -2.0f;
  (*c.z_ir)[c.at(c.H / 2 - 1, 20)] = 2.0f;
  c.depth[c.at(yb(30), 30)] = kNaN;
  c.depth[c.at(c.H / 2, 35)] = 0.0f;
  c.phi_floor(40) = 0.001f;
  (*c.z_bg)[c.at(ya(50), 50)] = -2.0f;
  // Boundaries exactly on a pixel-centre latitude and one float either side: y_B / y_A flip there.
  for (int k = 0; k < 3; ++k) {
    const float f = static_cast<float>(latitude(300 + 7 * k, c.H));
    c.phi_floor(60 + k) = f;
    c.phi_floor(63 + k) = std::nextafter(f, 0.0f);
    c.phi_floor(66 + k) = std::nextafter(f, 2.0f);
    const float u = static_cast<float>(latitude(200 - 5 * k, c.H));
    c.phi_ceil(70 + k) = u;
    c.phi_ceil(73 + k) = std::nextafter(u, 0.0f);
    c.phi_ceil(76 + k) = std::nextafter(u, -2.0f);
  }
  // The row the reference picks is made unusable: the GPU agrees on validity only if it picks
  // the same row (the neighbour stays regular background).
  for (int x = 60; x < 69; ++x) (*c.z_bg)[c.at(yb(x), x)] = -1.0f;
  for (int x = 70; x < 79; ++x) (*c.z_bg)[c.at(ya(x), x)] = -1.0f;
  // The clip thresholds themselves and one float outside.
  c.phi_floor(80) = static_cast<float>(floor_latitude_min(c.H));
  c.phi_floor(81) = std::nextafter(static_cast<float>(floor_latitude_min(c.H)), 0.0f);
  c.phi_floor(82) = static_cast<float>(floor_latitude_max(c.H));
  c.phi_floor(83) = std::nextafter(static_cast<float>(floor_latitude_max(c.H)), 2.0f);
  for (auto mode : {CeilingMode::Kappa, CeilingMode::DepthBased})
    for (auto est : {HeightEstimator::BoundaryPixel, HeightEstimator::Horizon}) {
      BackgroundDepthOptions o;
      o.ceiling = mode;
      o.estimator = est;
      check_case(c, o, "validity rule " + std::to_string(int(mode)) + "/" + std::to_string(int(est)));
    }
  const GpuResult g = run_gpu(c, {});
  for (int x : {10, 20, 30, 35, 40}) EXPECT_EQ(g.s.column_valid[x], 0) << x;
  EXPECT_EQ(g.s.column_valid[50], 1);
}

// accurate_tan over the whole clip range: ρ(x)·tan(−φ_c)/h_u and ρ(x)·tan(φ_f)/h_c are 1 to a
// few ulp in every column (h_c from the pose is exact, h_u = κ·h_c is shared by all columns).
TEST(BackgroundDepthGpu, PerColumnTangentsAreAccurate) {
  const int W = 2048, H = 1024;
  HostCase c = scene_case(box_room(), W, H);
  for (int x = 0; x < W; ++x) {
    const double t = (x + 0.5) / W;
    c.phi_ceil(x) = static_cast<float>(ceiling_latitude_min(H) + t * (ceiling_latitude_max(H) - ceiling_latitude_min(H)));
    c.phi_floor(x) = static_cast<float>(floor_latitude_min(H) + t * (floor_latitude_max(H) - floor_latitude_min(H)));
  }
  // And clamped at every bound (the ones next to the poles are the ill-conditioned ones).
  for (int x : {0, 1, 2}) {
    c.phi_ceil(x) = -1.6f;
    c.phi_floor(x) = 1.6f;
    c.phi_ceil(W - 1 - x) = -1e-5f;
    c.phi_floor(W - 1 - x) = 1e-5f;
  }
  c.pose = std::array<float, 2>{1.5f, 1.3f};
  std::fill(c.z_ir->begin(), c.z_ir->end(), 1.0f);  // no valid column: h_c = ĥ_c exactly
  for (auto wall : {WallRangeSource::Ceiling, WallRangeSource::Floor}) {
    BackgroundDepthOptions o;
    o.wall_range = wall;
    o.rho_max = 1e7;
    o.depth_max = 1e9;
    const GpuResult g = run_gpu(c, o);
    ASSERT_EQ(g.s.h_c, 1.5f);
    double worst = 0;
    for (int x = 0; x < W; ++x) {
      // The reference's clamp: in double, of the float input.
      const double t = wall == WallRangeSource::Ceiling ? std::tan(-clamp_ceiling_latitude(c.phi_ceil(x), H))
                                                        : std::tan(clamp_floor_latitude(c.phi_floor(x), H));
      const double h = wall == WallRangeSource::Ceiling ? g.s.h_u : g.s.h_c;
      worst = std::max(worst, std::abs(g.s.rho[x] * t / h - 1.0));
    }
    // tan ≤ 3 ulp, the division and the float ρ ½ ulp each: 4 ulp = 2.4e-7.
    EXPECT_LE(worst, 2.4e-7) << (wall == WallRangeSource::Ceiling ? "ceiling" : "floor");
    std::printf("[tan] %s-driven ρ: worst relative error %.2e\n", wall == WallRangeSource::Ceiling ? "ceiling" : "floor",
                worst);
    check_case(c, o, "tangent sweep");
  }
}

// Manhattan mode: the host decodes the layout, ρ(x) comes from the polygon; an invalid polygon
// falls back to raw; absolute ρ in metres also works.
TEST(BackgroundDepthGpu, ManhattanHostWallRange) {
  const int W = 1024, H = 512;
  for (const AnalyticRoom& room : {box_room(), l_room()}) {
    HostCase c = scene_case(room, W, H);
    const CornerLayout gt = corners_from_floor_plan(room.plan, room.h_c, room.h_u, W, H);
    for (int x = 0; x < W; ++x) {
      double d = 1e9;
      for (const auto& k : gt.corners) {
        const double a = std::abs(x - k.x);
        d = std::min({d, a, W - a});
      }
      const double p = std::min(std::pow(0.96, d), 1.0 - 1e-6);
      c.layout[3 * x] = static_cast<float>(std::log(p / (1.0 - p)));
    }
    std::vector<double> cl(W), pc(W), pf(W);
    for (int x = 0; x < W; ++x) {
      cl[x] = c.layout[3 * x];
      pc[x] = c.layout[3 * x + 1];
      pf[x] = c.layout[3 * x + 2];
    }
    const LayoutDecodeResult dec = decode_manhattan_layout(cl.data(), pc.data(), pf.data(), W, H);
    HostWallRange wall;
    if (dec.valid) wall = {HostWallMode::UnitRange, wall_range_per_column(dec.plan_unit, W), dec.ratio.kappa};
    c.wall = wall;
    const GpuResult g = run_gpu(c, {});
    EXPECT_EQ(g.s.polygon_mode, dec.valid);
    check_case(c, {}, "manhattan");
    // And against the reference's own manhattan entry point.
    std::vector<float> pcf(W), pff(W), clf(W);
    for (int x = 0; x < W; ++x) {
      clf[x] = c.layout[3 * x];
      pcf[x] = c.layout[3 * x + 1];
      pff[x] = c.layout[3 * x + 2];
    }
    BackgroundDepthInputs<float> in;
    in.width = W;
    in.height = H;
    in.phi_ceil = pcf.data();
    in.phi_floor = pff.data();
    in.corner_logit = clf.data();
    in.depth = c.depth.data();
    in.z_bg = c.z_bg->data();
    in.z_ir = c.z_ir->data();
    const ManhattanBackgroundDepth m = compute_background_depth_manhattan(in);
    EXPECT_EQ(m.used_polygon, dec.valid);
    double worst = 0;
    for (size_t i = 0; i < c.depth.size(); ++i)
      if (m.result.background_valid[i])
        worst = std::max(worst, std::abs(g.db[i] - m.result.background_depth[i]) / m.result.background_depth[i]);
    EXPECT_LE(worst, kDepthRel);
  }
  // Raw fallback through the same recording layout gives the raw result bit for bit.
  HostCase c = scene_case(l_room(), W, H);
  const GpuResult raw = run_gpu(c, {});
  c.wall = HostWallRange{};
  const GpuResult fallback = run_gpu(c, {});
  EXPECT_FALSE(fallback.s.polygon_mode);
  for (size_t i = 0; i < c.depth.size(); ++i) ASSERT_TRUE(same_bits(raw.df[i], fallback.df[i])) << i;
  // ρ in metres with the true camera height from the pose: the room's own depth.
  const AnalyticRoom box = box_room();
  HostCase m = scene_case(box, W, H);
  m.pose = std::array<float, 2>{1.5f, 1.3f};
  std::fill(m.z_ir->begin(), m.z_ir->end(), 1.0f);  // pose only; κ·h_c = 1.3
  m.wall = HostWallRange{HostWallMode::Metres, wall_range_per_column(box.plan, W), std::nullopt};
  const GpuResult gm = run_gpu(m, {});
  EXPECT_TRUE(gm.s.polygon_mode);
  const PrismDepth truth = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  double worst = 0;
  for (size_t i = 0; i < truth.depth.size(); ++i) {
    ASSERT_EQ(gm.valid[i], 1.0f);
    worst = std::max(worst, std::abs(gm.db[i] - truth.depth[i]) / truth.depth[i]);
  }
  EXPECT_LE(worst, kDepthRel);
}

// The whole thing records into one Recording after a producer of D_p and is submitted once,
// with no readback in between; re-submitting the same recording gives the same bits.
TEST(BackgroundDepthGpu, RecordsIntoOneRecordingAfterAProducer) {
  auto& ctx = test::context();
  HostCase c = perturbed_case(l_room(), 1024, 99);
  BackgroundDepthGpu geo(ctx, {}, c.H, c.W);
  const GpuResult direct = run_gpu(c, {});

  // The producer writes D_p = 2·(D_p/2) (exact in float) into the tensor the kernels read.
  std::vector<float> half(c.depth.size());
  for (size_t i = 0; i < half.size(); ++i) half[i] = c.depth[i] * 0.5f;
  CaseTensors t(c, geo);
  upload(ctx, t.in.depth, std::vector<float>(c.depth.size(), kNaN));
  const auto src = test::upload({c.H, c.W}, half);
  ops::Elementwise::Params ep;
  ep.kind = ops::Elementwise::Kind::Affine;
  ep.alpha = 2.0f;
  ep.beta = 0.0f;
  ops::Elementwise producer(ctx, ep);
  Recording rec(ctx);
  producer.record(rec, src, src, t.in.depth, "producer");
  geo.record(rec, t.in, t.out);
  ASSERT_EQ(rec.dispatch_count(), 3u);
  EXPECT_TRUE(rec.records()[1].barrier_before);  // reads D_p after the producer wrote it
  EXPECT_TRUE(rec.records()[2].barrier_before);  // reads the scalars the reduction wrote
  for (int round = 0; round < 2; ++round) {
    t.refill_nan();
    rec.submit();
    const GpuResult g = t.read(geo);
    for (size_t i = 0; i < c.depth.size(); ++i) {
      ASSERT_TRUE(same_bits(g.db[i], direct.db[i])) << i;
      ASSERT_TRUE(same_bits(g.w[i], direct.w[i])) << i;
      ASSERT_TRUE(same_bits(g.df[i], direct.df[i])) << i;
      ASSERT_TRUE(same_bits(g.valid[i], direct.valid[i])) << i;
    }
    EXPECT_EQ(g.s.h_c, direct.s.h_c);
    EXPECT_EQ(g.s.valid_columns, direct.s.valid_columns);
  }
}

TEST(BackgroundDepthGpu, RejectsBadSizesAndTensors) {
  auto& ctx = test::context();
  EXPECT_THROW(BackgroundDepthGpu(ctx, {}, 256, 510), Error);   // W % 4
  EXPECT_THROW(BackgroundDepthGpu(ctx, {}, 2048, 8192), Error); // W > 4096
  EXPECT_THROW(BackgroundDepthGpu(ctx, {}, 4, 8), Error);       // H < 8
  BackgroundDepthOptions bad;
  bad.min_valid_columns = 0;
  EXPECT_THROW(BackgroundDepthGpu(ctx, bad, 64, 128), Error);
  bad = {};
  bad.w_max = 2.0;
  EXPECT_THROW(BackgroundDepthGpu(ctx, bad, 64, 128), Error);

  const HostCase c = scene_case(box_room(), 128, 64);
  BackgroundDepthGpu geo(ctx, {}, 64, 128);
  CaseTensors t(c, geo);
  Recording rec(ctx);
  GeometryInputs in = t.in;
  in.layout = in.layout.reshaped({128 * 3});
  in.layout.shape = {64, 3};  // half the columns
  EXPECT_THROW(geo.record(rec, in, t.out), Error);
  GeometryOutputs out = t.out;
  out.weight = out.background_depth;  // two outputs in one buffer
  EXPECT_THROW(geo.record(rec, t.in, out), Error);
  out = t.out;
  out.scalars.shape = {10};
  EXPECT_THROW(geo.record(rec, t.in, out), Error);
  try {
    geo.record(rec, in, t.out);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("layout"), std::string::npos) << e.what();
  }
}

// GPU time of both kernels at 512×1024 (GPU timestamps): reported, not asserted.
TEST(BackgroundDepthGpu, Timing512x1024) {
  auto& ctx = test::context();
  if (!ctx.caps().timestamps) GTEST_SKIP() << "device has no timestamps";
  HostCase c = perturbed_case(box_room(), 1024, 5);
  BackgroundDepthGpu geo(ctx, {}, c.H, c.W);
  CaseTensors t(c, geo);
  Recording rec(ctx, RecordingOptions{true});
  geo.record(rec, t.in, t.out);
  rec.submit();  // warm-up
  std::vector<double> reduce, fusion;
  for (int i = 0; i < 9; ++i) {
    rec.submit();
    reduce.push_back(rec.records()[0].gpu_ms);
    fusion.push_back(rec.records()[1].gpu_ms);
  }
  std::sort(reduce.begin(), reduce.end());
  std::sort(fusion.begin(), fusion.end());
  std::printf("[timing] %s: room_layout_reduce median %.3f ms (min %.3f), background_fusion median %.3f ms (min %.3f)\n",
              ctx.caps().name.c_str(), reduce[4], reduce[0], fusion[4], fusion[0]);
  EXPECT_GT(reduce[4], 0.0);
  EXPECT_GT(fusion[4], 0.0);
}
