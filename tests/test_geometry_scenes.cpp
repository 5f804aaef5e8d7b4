// docs/spec/GEOMETRY.md §4: analytic scenes BOX, L and BOX_YAW30 — T1, T3, T7, T8 and the §4.1 samples.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/background_depth_ref.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/room_polygon.h"

using namespace pagc::geometry;

namespace {

constexpr int W = 1024, H = 512;
constexpr double kInf = std::numeric_limits<double>::infinity();

// BOX closed form of §4.1.
double box_closed_form(const Eigen::Vector3d& d) {
  const double dx = d.x() > 0 ? 2.8 / d.x() : -1.2 / d.x();
  const double dz = d.z() > 0 ? 3.1 / d.z() : -1.9 / d.z();
  const double dy = d.y() > 0 ? 1.5 / d.y() : 1.3 / (-d.y());
  return std::min({dx, dz, dy});
}

// Independent full 3D ray caster: walls as vertical rectangles, floor and ceiling as polygons
// with a winding-number inclusion test. Shares no code with room_polygon.
bool inside_winding(const FloorPlan& p, double x, double z) {
  int wn = 0;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    const double is_left = (b.x() - a.x()) * (z - a.y()) - (x - a.x()) * (b.y() - a.y());
    if (a.y() <= z) {
      if (b.y() > z && is_left > 0) ++wn;
    } else if (b.y() <= z && is_left < 0) {
      --wn;
    }
  }
  return wn != 0;
}

double ray_cast_3d(const FloorPlan& p, double h_c, double h_u, const Eigen::Vector3d& d) {
  double best = kInf;
  const double slack = 1e-9;
  if (d.y() > 0) {  // floor y = h_c
    const double t = h_c / d.y();
    if (inside_winding(p, t * d.x(), t * d.z())) best = std::min(best, t);
  } else if (d.y() < 0) {  // ceiling y = −h_u
    const double t = -h_u / d.y();
    if (inside_winding(p, t * d.x(), t * d.z())) best = std::min(best, t);
  }
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[i], b = p[(i + 1) % n];
    const Eigen::Vector2d e = b - a;
    const Eigen::Vector2d nrm(-e.y(), e.x());  // wall plane normal in (x, z)
    const double denom = nrm.x() * d.x() + nrm.y() * d.z();
    if (std::abs(denom) < 1e-15) continue;
    const double t = (nrm.x() * a.x() + nrm.y() * a.y()) / denom;
    if (t <= 0) continue;
    const Eigen::Vector2d q(t * d.x(), t * d.z());
    const double s = (q - a).dot(e) / e.squaredNorm();
    const double y = t * d.y();
    if (s >= -slack && s <= 1 + slack && y >= -h_u - slack && y <= h_c + slack)
      best = std::min(best, t);
  }
  return best;
}

double max_abs_vs_caster(const AnalyticRoom& r) {
  const PrismDepth d = render_room_depth(r.plan, r.h_c, r.h_u, W, H);
  double m = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      m = std::max(m, std::abs(d.at(y, x) - ray_cast_3d(r.plan, r.h_c, r.h_u, pixel_ray(x, y, W, H))));
  return m;
}

double image_mean(const PrismDepth& d) {
  double s = 0;
  for (double v : d.depth) s += v;
  return s / static_cast<double>(d.depth.size());
}

}  // namespace

// T1: render vs closed form (BOX) and vs the independent 3D ray caster (L, YAW30), < 1e-9 m.
TEST(GeometryScenes, T1_RenderMatchesClosedFormAndRayCaster) {
  const AnalyticRoom box = box_room();
  const PrismDepth d = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  double m = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      m = std::max(m, std::abs(d.at(y, x) - box_closed_form(pixel_ray(x, y, W, H))));
  EXPECT_LT(m, 1e-9) << "BOX vs closed form";
  EXPECT_LT(max_abs_vs_caster(box), 1e-9) << "BOX vs 3D caster";
  EXPECT_LT(max_abs_vs_caster(l_room()), 1e-9) << "L vs 3D caster";
  EXPECT_LT(max_abs_vs_caster(box_room_yawed(30.0 * kPi / 180.0)), 1e-9) << "YAW30 vs 3D caster";
}

// §4.1 BOX samples, per-column samples, image statistics and corners.
TEST(GeometryScenes, BoxSamples) {
  const AnalyticRoom box = box_room();
  const PrismDepth d = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  struct S { int y, x; double v; };
  for (const S& s : {S{256, 512, 3.100029179}, S{255, 511, 3.100029179}, S{256, 0, 1.900017884},
                     S{256, 768, 2.800026355}, S{256, 256, 1.200011295}, S{100, 256, 1.593499677},
                     S{400, 512, 1.935600990}, S{300, 900, 2.716420350}, S{450, 100, 1.613526262},
                     S{120, 640, 1.759402221}, S{0, 0, 1.300006118}, S{511, 1023, 1.500007059}})
    EXPECT_NEAR(d.at(s.y, s.x), s.v, 1e-9) << "D[" << s.y << "," << s.x << "]";
  EXPECT_EQ(d.label[100 * W + 256], SurfaceLabel::Ceiling);
  EXPECT_EQ(d.label[400 * W + 512], SurfaceLabel::Floor);
  EXPECT_EQ(d.label[256 * W + 512], SurfaceLabel::Wall);
  EXPECT_NEAR(image_mean(d), 1.960476170, 1e-9);
  EXPECT_NEAR(*std::min_element(d.depth.begin(), d.depth.end()), 1.200011295, 1e-9);
  EXPECT_NEAR(*std::max_element(d.depth.begin(), d.depth.end()), 4.426425363, 1e-9);

  const ColumnBoundaries b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  struct C { int x; double rho, pf, pc; };
  for (const C& c : {C{0, 1.900008942, 0.668287130, -0.600048020},
                     C{512, 3.100014589, 0.450659481, -0.397077767},
                     C{640, 3.947705165, 0.363118685, -0.318120901},
                     C{768, 2.800013177, 0.491807217, -0.434668418}}) {
    EXPECT_NEAR(b.rho[c.x], c.rho, 1e-9) << "x=" << c.x;
    EXPECT_NEAR(b.phi_floor[c.x], c.pf, 1e-9) << "x=" << c.x;
    EXPECT_NEAR(b.phi_ceil[c.x], c.pc, 1e-9) << "x=" << c.x;
  }

  const CornerLayout cl = corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H);
  const double want[4][3] = {{91.306277, 170.027131, 351.422525},
                             {451.307972, 194.744594, 324.582810},
                             {631.220284, 206.329886, 311.684308},
                             {864.665353, 195.721055, 323.502871}};
  ASSERT_EQ(cl.corners.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(cl.corners[k].x, want[k][0], 1e-6);
    EXPECT_NEAR(cl.corners[k].y_ceil, want[k][1], 1e-6);
    EXPECT_NEAR(cl.corners[k].y_floor, want[k][2], 1e-6);
  }
}

// T7 and the L samples: one ρ discontinuity (col 399 → 400), the occluded corner v4 is never hit.
TEST(GeometryScenes, T7_LRoomOcclusion) {
  const AnalyticRoom l = l_room();
  const std::vector<double> rho = wall_range_per_column(l.plan, W);
  EXPECT_NEAR(rho[398], 6.126660930, 1e-9);
  EXPECT_NEAR(rho[399], 6.095500745, 1e-9);
  EXPECT_NEAR(rho[400], 2.193681122, 1e-9);
  EXPECT_NEAR(rho[401], 2.182799123, 1e-9);
  int jumps = 0, jump_at = -1;
  for (int x = 0; x < W; ++x)
    if (std::abs(rho[(x + 1) % W] - rho[x]) > 0.1) { ++jumps; jump_at = (x + 1) % W; }
  EXPECT_EQ(jumps, 1);
  EXPECT_EQ(jump_at, 400);

  const Eigen::Vector2d v4 = l.plan[4];
  for (int x = 0; x < W; ++x) {
    const WallHit h = first_wall_hit(l.plan, longitude(x, W));
    ASSERT_GE(h.edge, 0);
    EXPECT_NE(h.edge, 3) << "edge v3→v4 faces away from the camera, x=" << x;
    const Eigen::Vector2d p = h.t * floor_direction(longitude(x, W));
    EXPECT_GT((p - v4).norm(), 0.01) << "x=" << x;
  }
  const double th_v4 = std::atan2(v4.x(), v4.y());
  EXPECT_LT(first_wall_hit(l.plan, th_v4).t, v4.norm() - 0.5);

  const PrismDepth d = render_room_depth(l.plan, l.h_c, l.h_u, W, H);
  struct S { int y, x; double v; };
  for (const S& s : {S{256, 512, 1.700016001}, S{256, 399, 6.095529432}, S{256, 400, 2.193691445},
                     S{256, 0, 1.300012236}, S{100, 256, 1.409634330}, S{300, 900, 1.858603397},
                     S{450, 100, 1.667310471}, S{500, 640, 1.553866866}, S{5, 5, 1.150655178}})
    EXPECT_NEAR(d.at(s.y, s.x), s.v, 1e-9) << "D[" << s.y << "," << s.x << "]";
  EXPECT_NEAR(image_mean(d), 1.873184188, 1e-9);
  EXPECT_NEAR(*std::max_element(d.depth.begin(), d.depth.end()), 6.617178786, 1e-9);

  // Corners in HorizonNet order: v0, v5, v4 (occluded), v3 (occluder), v2, v1 — x decreases
  // from v4 to v3, as occluded corners do in label files.
  const CornerLayout cl = corners_from_floor_plan(l.plan, l.h_c, l.h_u, W, H);
  const double want[6][3] = {{208.680402, 215.474637, 308.596700},
                             {388.870846, 226.692906, 294.003686},
                             {464.318237, 217.960943, 305.391092},
                             {399.222781, 177.070054, 355.449799},
                             {634.562885, 180.904080, 351.022290},
                             {878.700310, 172.572572, 360.568253}};
  ASSERT_EQ(cl.corners.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(cl.corners[k].x, want[k][0], 1e-6) << k;
    EXPECT_NEAR(cl.corners[k].y_ceil, want[k][1], 1e-6) << k;
    EXPECT_NEAR(cl.corners[k].y_floor, want[k][2], 1e-6) << k;
  }
  EXPECT_LT(cl.corners[3].x, cl.corners[2].x);
}

TEST(GeometryScenes, Yaw30Samples) {
  const AnalyticRoom r = box_room_yawed(30.0 * kPi / 180.0);
  const double want[4][2] = {{-1.98923, -1.045448}, {1.474871, -3.045448},
                             {3.974871, 1.284679}, {0.51077, 3.284679}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.plan[k].x(), want[k][0], 1e-6);
    EXPECT_NEAR(r.plan[k].y(), want[k][1], 1e-6);
  }
  const PrismDepth d = render_room_depth(r.plan, r.h_c, r.h_u, W, H);
  EXPECT_NEAR(d.at(256, 512), 2.412844159, 1e-9);
  EXPECT_NEAR(d.at(256, 0), 2.190072411, 1e-9);
  EXPECT_NEAR(d.at(300, 900), 3.033894830, 1e-9);
  // corner x = BOX corner x + 85.3333 (30° of 1024 columns), modulo W
  const auto cb = corners_from_floor_plan(box_room().plan, 1.5, 1.3, W, H);
  const auto cy = corners_from_floor_plan(r.plan, 1.5, 1.3, W, H);
  for (const auto& c : cb.corners) {
    const double want_x = std::fmod(c.x + 1024.0 / 12.0, W);
    const bool found = std::any_of(cy.corners.begin(), cy.corners.end(), [&](const LayoutCorner& k) {
      return std::abs(k.x - want_x) < 1e-6 && std::abs(k.y_floor - c.y_floor) < 1e-6;
    });
    EXPECT_TRUE(found) << "BOX corner at x=" << c.x;
  }
}

// T8: yaw 45° is an exact roll by 128 columns; mirroring x_c → −x_c is an exact left-right flip.
TEST(GeometryScenes, T8_RollAndFlipEquivariance) {
  const AnalyticRoom box = box_room();
  const PrismDepth d = render_room_depth(box.plan, box.h_c, box.h_u, W, H);
  const AnalyticRoom yawed = box_room_yawed(2 * kPi * 128 / W);
  const PrismDepth dy = render_room_depth(yawed.plan, box.h_c, box.h_u, W, H);
  FloorPlan mirrored;
  for (const auto& v : box.plan) mirrored.emplace_back(-v.x(), v.y());
  const PrismDepth dm = render_room_depth(mirrored, box.h_c, box.h_u, W, H);
  double e_roll = 0, e_flip = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      e_roll = std::max(e_roll, std::abs(dy.at(y, x) - d.at(y, wrap_column(x - 128, W))));
      e_flip = std::max(e_flip, std::abs(dm.at(y, x) - d.at(y, W - 1 - x)));
    }
  EXPECT_LT(e_roll, 1e-12);
  EXPECT_LT(e_flip, 1e-12);
  // Reversed layout columns give the mirrored room's boundaries too.
  const auto b = render_boundaries(box.plan, box.h_c, box.h_u, W);
  const auto bm = render_boundaries(mirrored, box.h_c, box.h_u, W);
  for (int x = 0; x < W; ++x) EXPECT_NEAR(bm.phi_floor[x], b.phi_floor[W - 1 - x], 1e-13);
}

// T3: GT polygon → float corners → per-column boundaries (cor_2_1d) → D_b with GT h_c:
// RMSE < 1e-6 m (the paper's Tab. VII row 4 reports 0.0011).
TEST(GeometryScenes, T3_LayoutRoundTrip) {
  for (const AnalyticRoom& r : {box_room(), l_room(), box_room_yawed(30.0 * kPi / 180.0)}) {
    const CornerLayout cl = corners_from_floor_plan(r.plan, r.h_c, r.h_u, W, H);
    const CornerBoundaries b = boundaries_from_corners(cl);
    const PrismDepth truth = render_room_depth(r.plan, r.h_c, r.h_u, W, H);

    // Per-column boundaries from corners equal the ray-cast ones (nearest wall, occlusion).
    const ColumnBoundaries rb = render_boundaries(r.plan, r.h_c, r.h_u, W);
    double eb = 0;
    for (int x = 0; x < W; ++x)
      eb = std::max({eb, std::abs(b.phi_ceil[x] - rb.phi_ceil[x]),
                     std::abs(b.phi_floor[x] - rb.phi_floor[x])});
    EXPECT_LT(eb, 1e-12);

    // Raw mode with GT h_c as the only height (no column usable for h_geo), κ from the layout.
    std::vector<double> zir(static_cast<size_t>(W) * H, 5.0);  // all irregular → |V| = 0
    BackgroundDepthInputs<double> in;
    in.width = W;
    in.height = H;
    in.phi_ceil = b.phi_ceil.data();
    in.phi_floor = b.phi_floor.data();
    in.depth = truth.depth.data();
    in.z_ir = zir.data();
    in.h_pose = r.h_c;
    const BackgroundDepthResult res = compute_background_depth(in);
    ASSERT_EQ(res.height_source, HeightSource::PoseOnly);
    ASSERT_NEAR(res.h_u, r.h_u, 1e-12);
    double sq = 0;
    size_t n = 0;
    for (size_t i = 0; i < truth.depth.size(); ++i) {
      ASSERT_TRUE(res.background_valid[i]);
      const double e = res.background_depth[i] - truth.depth[i];
      sq += e * e;
      ++n;
    }
    EXPECT_LT(std::sqrt(sq / n), 1e-6);
  }
}
