// Real data (docs/spec/GEOMETRY.md §1.3–§1.4, §3, §5.2; data/README.md). Skips with a message when
// PAGC_SHARED_DIR/data is absent. Licensed data is only read, never copied.
//
// mp3d_jtcxE69GiFV_001ad2ad: MatterportLayout GT layout (normalised to a 1.6 m camera) and the
//   UniFuse-stitched depth, 2048×1024. The layout frame is rotated against the depth by +134 of
//   2048 columns (yaw added to every layout azimuth; the opposite sign is checked to be wrong).
// zind_sample_tour_000 panos 15 and 18: metric layouts, camera height 1.435 m.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "panorama/geometry/background_depth_ref.h"
#include "panorama/geometry/dataset_layouts.h"
#include "panorama/geometry/height_ratio.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/room_polygon.h"

namespace fs = std::filesystem;
using namespace pagc::geometry;

namespace {

fs::path data_dir() {
  const char* s = std::getenv("PAGC_SHARED_DIR");
  return s ? fs::path(s) / "data" : fs::path();
}

std::string missing_data(const char* rel) {
  if (data_dir().empty()) return "PAGC_SHARED_DIR not set: real-data test skipped";
  if (!fs::exists(data_dir() / rel)) return (data_dir() / rel).string() + " absent: real-data test skipped";
  return "";
}

#define REQUIRE_DATA(rel)                               \
  do {                                                  \
    const std::string why_ = missing_data(rel);         \
    if (!why_.empty()) GTEST_SKIP() << why_;            \
  } while (0)

struct Mp3d {
  int W = 0, H = 0;
  std::vector<double> depth;  // metres, 0 = invalid
  DatasetLayout layout;       // normalised 1.6 m camera
  FloorPlan plan;             // rotated into the depth's frame
};

constexpr double kMp3dOffsetColumns = 134.0;

Mp3d load_mp3d(double sign = +1.0) {
  const fs::path dir = data_dir() / "mp3d_jtcxE69GiFV_001ad2ad";
  const cv::Mat d16 = cv::imread((dir / "depth_gt.png").string(), cv::IMREAD_UNCHANGED);
  Mp3d m;
  if (d16.empty() || d16.type() != CV_16UC1) return m;
  m.W = d16.cols;
  m.H = d16.rows;
  m.depth.resize(static_cast<size_t>(m.W) * m.H);
  for (int y = 0; y < m.H; ++y)
    for (int x = 0; x < m.W; ++x) m.depth[static_cast<size_t>(y) * m.W + x] = d16.at<uint16_t>(y, x) / 4000.0;
  m.layout = read_matterport_layout((dir / "layout_gt_mp3dlayout.json").string());
  m.plan = rotate_floor_plan(m.layout.plan, sign * 2.0 * kPi * kMp3dOffsetColumns / m.W);
  return m;
}

// §5.2: median of D·sin φ over valid pixels the layout calls floor, ≥ 10 rows below the floor
// boundary (and of −D·sin φ over ceiling pixels ≥ 10 rows above the ceiling boundary).
void floor_and_ceiling_medians(const Mp3d& m, double* h_c, double* h_u) {
  const ColumnBoundaries bl =
      render_boundaries(m.plan, m.layout.camera_height, m.layout.ceiling_distance, m.W);
  std::vector<double> f, c;
  for (int x = 0; x < m.W; ++x) {
    const double yf = row_of(bl.phi_floor[x], m.H), yc = row_of(bl.phi_ceil[x], m.H);
    for (int y = 0; y < m.H; ++y) {
      const double d = m.depth[static_cast<size_t>(y) * m.W + x];
      if (!(d > 0)) continue;
      if (y > yf + 10) f.push_back(d * std::sin(latitude(y, m.H)));
      if (y < yc - 10) c.push_back(-d * std::sin(latitude(y, m.H)));
    }
  }
  *h_c = median(f);
  *h_u = median(c);
}

double median_relative_error(const std::vector<double>& est, const std::vector<double>& gt) {
  std::vector<double> rel;
  for (size_t i = 0; i < gt.size(); ++i)
    if (gt[i] > 0) rel.push_back(std::abs(est[i] - gt[i]) / gt[i]);
  return median(rel);
}

}  // namespace

// PA-BDR's camera height (E1 at the floor boundary over valid columns) from the GT depth and the
// GT layout, with the §5.2 irregular mask in its relative mode (the layout scale is nominal):
// columns whose sampled pixels disagree with the layout depth by > 5 % are left out.
TEST(GeometryRealData, Mp3dCameraHeightAtFloorBoundary) {
  REQUIRE_DATA("mp3d_jtcxE69GiFV_001ad2ad/depth_gt.png");
  const Mp3d m = load_mp3d();
  ASSERT_EQ(m.W, 2048);
  ASSERT_EQ(m.H, 1024);
  EXPECT_DOUBLE_EQ(m.layout.camera_height, 1.6);
  const ColumnBoundaries b =
      render_boundaries(m.plan, m.layout.camera_height, m.layout.ceiling_distance, m.W);
  const PrismDepth nominal =
      render_room_depth(m.plan, m.layout.camera_height, m.layout.ceiling_distance, m.W, m.H);
  const size_t n = m.depth.size();
  std::vector<double> z_bg(n), z_ir(n);
  for (size_t i = 0; i < n; ++i) {
    const double d = m.depth[i];
    z_bg[i] = d > 0 ? 4.0 : -4.0;
    z_ir[i] = (d > 0 && std::abs(nominal.depth[i] - d) / d > 0.05) ? 4.0 : -4.0;
  }
  BackgroundDepthInputs<double> in;
  in.width = m.W;
  in.height = m.H;
  in.phi_ceil = b.phi_ceil.data();
  in.phi_floor = b.phi_floor.data();
  in.depth = m.depth.data();
  in.z_bg = z_bg.data();
  in.z_ir = z_ir.data();
  const BackgroundDepthResult r = compute_background_depth(in);
  ASSERT_TRUE(r.h_geo.has_value()) << "valid columns: " << r.valid_columns;
  EXPECT_GE(r.valid_columns, 100);
  EXPECT_NEAR(*r.h_geo, 1.60, 0.05) << "valid columns " << r.valid_columns;
  EXPECT_NEAR(r.h_c, *r.h_geo, 1e-12);

  double h_c, h_u;
  floor_and_ceiling_medians(m, &h_c, &h_u);
  EXPECT_NEAR(h_c, 1.60, 0.05) << "floor-pixel median (§5.2)";
  EXPECT_NEAR(h_u, 1.02, 0.05) << "ceiling-pixel median";
}

// Background depth from the GT layout, scaled to the depth's camera height, against the GT depth:
// median relative error < 5 % over valid pixels (furniture makes the mean larger).
TEST(GeometryRealData, Mp3dBackgroundDepthMatchesGt) {
  REQUIRE_DATA("mp3d_jtcxE69GiFV_001ad2ad/depth_gt.png");
  const Mp3d m = load_mp3d();
  ASSERT_FALSE(m.depth.empty());
  double h_c, h_u;
  floor_and_ceiling_medians(m, &h_c, &h_u);
  // The floor plan scales with the camera height (its corners come from the floor boundary);
  // the layout's own ceiling (κ = 0.604, 0.966 m at 1.6) is 6 % below the depth's, so the
  // ceiling distance is taken from the depth as well.
  const FloorPlan metric = scale_floor_plan(m.plan, h_c / m.layout.camera_height);
  const PrismDepth db = render_room_depth(metric, h_c, h_u, m.W, m.H);
  const double err = median_relative_error(db.depth, m.depth);
  EXPECT_LT(err, 0.05);

  // The same through the reference in polygon mode, with h_c given as the pose estimate.
  const ColumnBoundaries b = render_boundaries(m.plan, 1.6, h_u * 1.6 / h_c, m.W);
  std::vector<double> rho_unit = wall_range_per_column(m.plan, m.W);
  for (double& v : rho_unit) v /= m.layout.camera_height;
  std::vector<double> all_ir(m.depth.size(), 4.0);
  BackgroundDepthInputs<double> in;
  in.width = m.W;
  in.height = m.H;
  in.phi_ceil = b.phi_ceil.data();
  in.phi_floor = b.phi_floor.data();
  in.depth = m.depth.data();
  in.z_ir = all_ir.data();
  in.h_pose = h_c;
  in.wall_range_unit = rho_unit.data();
  const BackgroundDepthResult r = compute_background_depth(in);
  ASSERT_TRUE(r.layout_valid);
  EXPECT_NEAR(r.h_u, h_u, 1e-9);
  double e = 0;
  for (size_t i = 0; i < db.depth.size(); ++i)
    if (r.background_valid[i]) e = std::max(e, std::abs(r.background_depth[i] - db.depth[i]));
  EXPECT_LT(e, 1e-9);

  // The rotation has a sign: the other one is far off.
  const Mp3d wrong = load_mp3d(-1.0);
  const PrismDepth dw =
      render_room_depth(scale_floor_plan(wrong.plan, h_c / 1.6), h_c, h_u, m.W, m.H);
  EXPECT_GT(median_relative_error(dw.depth, m.depth), 0.10);
}

namespace {

// ZInD's own projection (data/README.md), on its local coordinates (z up).
Eigen::Vector2d zind_project(double x, double y, double z, int W, int H) {
  const double th = std::atan2(-x, y);
  const double rho = std::sqrt(x * x + y * y + z * z);
  return {(th + kPi) / (2 * kPi) * (W - 1), (1.0 - (std::asin(z / rho) + kPi / 2) / kPi) * (H - 1)};
}

struct ZindPano {
  std::string key, image;
  std::vector<Eigen::Vector2d> local;  // raw local vertices
  double scale = 0, cam = 0, ceil = 0;
};

ZindPano zind_raw(const fs::path& json, const std::string& key) {
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  const double mpc = j["scale_meters_per_coordinate"]["floor_01"].get<double>();
  for (const auto& [cr, parts] : j["merger"]["floor_01"].items())
    for (const auto& [pr, panos] : parts.items())
      if (panos.contains(key)) {
        const auto& p = panos[key];
        ZindPano z;
        z.key = key;
        z.image = p["image_path"].get<std::string>();
        z.scale = p["floor_plan_transformation"]["scale"].get<double>() * mpc;
        z.cam = p["camera_height"].get<double>();
        z.ceil = p["ceiling_height"].get<double>();
        for (const auto& v : p["layout_visible"]["vertices"])
          z.local.emplace_back(v[0].get<double>(), v[1].get<double>());
        return z;
      }
  return {};
}

// Mean intensity step across per-column rows (5 rows above vs 5 below) in a blurred grey image:
// large on the wall/floor line (white wall, darker floor), small inside one surface.
double step_score(const cv::Mat& g, const std::vector<double>& rows, double shift) {
  double s = 0;
  int n = 0;
  for (int x = 0; x < g.cols; ++x) {
    const int y = static_cast<int>(std::lround(rows[x] + shift));
    if (y < 6 || y >= g.rows - 6) continue;
    s += std::abs(g.at<float>(y - 5, x) - g.at<float>(y + 5, x));
    ++n;
  }
  return n ? s / n : 0.0;
}

std::vector<double> floor_rows(const FloorPlan& plan, const DatasetLayout& lay, int W, int H) {
  const ColumnBoundaries b = render_boundaries(plan, lay.camera_height, lay.ceiling_distance, W);
  std::vector<double> r(W);
  for (int x = 0; x < W; ++x) r[x] = row_of(b.phi_floor[x], H);
  return r;
}

}  // namespace

// ZInD panos 15 and 18: metric layout + camera height 1.435 m → per-column boundaries and
// background depth, checked against ZInD's own projection formula (< 1 px) and against the image.
TEST(GeometryRealData, ZindLayoutsBoundariesAndDepth) {
  REQUIRE_DATA("zind_sample_tour_000/zind_data.json");
  const fs::path dir = data_dir() / "zind_sample_tour_000";
  for (const std::string key : {"pano_15", "pano_18"}) {
    SCOPED_TRACE(key);
    const DatasetLayout lay = read_zind_layout((dir / "zind_data.json").string(), key);
    const ZindPano raw = zind_raw(dir / "zind_data.json", key);
    ASSERT_FALSE(raw.local.empty());
    EXPECT_NEAR(lay.camera_height, 1.435, 5e-4);  // data/README.md: metric camera height
    EXPECT_NEAR(lay.camera_height, raw.cam * raw.scale, 1e-12);
    ASSERT_TRUE(contains_origin(lay.plan));
    const cv::Mat img = cv::imread((dir / raw.image).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty());
    const int W = img.cols, H = img.rows;
    ASSERT_EQ(W, 2048);

    // Corners: our conventions vs ZInD's formula on its own local coordinates.
    const double zf = -raw.cam, zc = raw.ceil - raw.cam;
    const CornerLayout cl = corners_from_floor_plan(lay.plan, lay.camera_height, lay.ceiling_distance, W, H);
    ASSERT_EQ(cl.corners.size(), raw.local.size());
    for (const auto& v : raw.local) {
      const Eigen::Vector2d pf = zind_project(v.x(), v.y(), zf, W, H);
      const Eigen::Vector2d pc = zind_project(v.x(), v.y(), zc, W, H);
      double best = 1e9;
      for (const auto& c : cl.corners)
        best = std::min(best, std::max({std::abs(c.x - pf.x()), std::abs(c.y_floor - pf.y()),
                                        std::abs(c.y_ceil - pc.y())}));
      EXPECT_LT(best, 1.0) << "vertex " << v.transpose();
    }

    // Per-column boundaries: the boundary point of every column, projected by ZInD's formula,
    // lands on that column and row within 1 px.
    const ColumnBoundaries b = render_boundaries(lay.plan, lay.camera_height, lay.ceiling_distance, W);
    double worst = 0;
    for (int x = 0; x < W; ++x) {
      ASSERT_TRUE(std::isfinite(b.rho[x]));
      const Eigen::Vector2d q = (b.rho[x] / raw.scale) * floor_direction(longitude(x, W));
      const Eigen::Vector2d pf = zind_project(-q.x(), q.y(), zf, W, H);  // back to ZInD local
      const Eigen::Vector2d pc = zind_project(-q.x(), q.y(), zc, W, H);
      double du = std::abs(pf.x() - x);
      du = std::min(du, W - du);
      worst = std::max({worst, du, std::abs(pf.y() - row_of(b.phi_floor[x], H)),
                        std::abs(pc.y() - row_of(b.phi_ceil[x], H))});
    }
    EXPECT_LT(worst, 1.0);

    // Background depth: the floor is 1.435 m below everywhere, PA-BDR recovers h_c and κ.
    const PrismDepth d = render_room_depth(lay.plan, lay.camera_height, lay.ceiling_distance, W, H);
    BackgroundDepthInputs<double> in;
    in.width = W;
    in.height = H;
    in.phi_ceil = b.phi_ceil.data();
    in.phi_floor = b.phi_floor.data();
    in.depth = d.depth.data();
    const BackgroundDepthResult r = compute_background_depth(in);
    EXPECT_EQ(r.valid_columns, W);
    EXPECT_NEAR(r.h_c, lay.camera_height, 1e-9);
    EXPECT_NEAR(*r.kappa, zc / raw.cam, 1e-9);
    EXPECT_NEAR(r.h_u, lay.ceiling_distance, 1e-9);
    for (int y = H - 1; y > H / 2; y -= 31)
      for (int x = 0; x < W; x += 97)
        if (d.label[static_cast<size_t>(y) * W + x] == SurfaceLabel::Floor) {
          ASSERT_NEAR(d.at(y, x) * std::sin(latitude(y, H)), lay.camera_height, 1e-12);
        }

    // The projected floor boundary sits on the image's wall/floor line: the intensity step
    // across it is well above the step 15 rows off, and above that of the mirrored layout
    // (x_c = +x_ZInD) — which a sign error in the frame mapping would produce.
    // Measured: pano 15 24.5 vs 8.7/14.1 (mirrored 19.5); pano 18 25.0 vs 3.8/6.9 (5.9).
    cv::Mat g;
    img.convertTo(g, CV_32F);
    cv::GaussianBlur(g, g, cv::Size(0, 0), 2.5);
    FloorPlan mirrored;
    for (const auto& v : lay.plan) mirrored.emplace_back(-v.x(), v.y());
    const std::vector<double> rows = floor_rows(lay.plan, lay, W, H);
    const double on = step_score(g, rows, 0.0);
    const double off = std::max(step_score(g, rows, -15.0), step_score(g, rows, 15.0));
    const double mir = step_score(g, floor_rows(mirrored, lay, W, H), 0.0);
    EXPECT_GT(on, 1.5 * off) << "on " << on << " off " << off;
    EXPECT_GT(on, 1.15 * mir) << "on " << on << " mirrored " << mir;
  }
}
