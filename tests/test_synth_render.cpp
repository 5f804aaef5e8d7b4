// synth/ rendering and ground truth (docs/SYNTH.md), checked for self-consistency on
// rendered samples (seeds 0..15 at 128×256, 4 at 256×512; files read back where the check is
// about the files):
//   floor pixels:     D·sin φ = h_c (float depth ≤ 1e-4 m; PNG mm ≤ 0.5 mm rounding + 1e-6)
//   ceiling pixels:   −D·sin φ = h_u (room ceiling)
//   regular background (bg ∧ ¬ir): |D_b − D| ≤ τ by construction; where the ray hits the
//                     enclosed room itself, the layout-rendered depth equals the depth
//                     (≤ 1e-4 relative; measured ~1e-16) and the §3.4 label matches
//   irregular.png:    exactly docs/spec/GEOMETRY.md §5.2 recomputed from the files (background.png,
//                     depth.npy, D_b from layout.txt corners + meta heights)
//   layout.txt:       round-trips through parse/read_cor_txt and layout.json's uv through
//                     from_uv_json; cor_2_1d boundaries of the read corners = render_boundaries
//   boundaries:       in columns that see only the enclosed room, the label switches
//                     ceiling → wall → floor exactly at y_c(x), y_f(x) (within 1 px)
//   bytes:            one seed writes identical files twice; another seed differs (camera none
//                     and phone)
// and prints the time per sample at 256×512 and 512×1024.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "panorama/geometry/conventions.h"
#include "panorama/geometry/irregular_annotation.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/room_polygon.h"
#include "panorama/output/npy_writer.h"
#include "synth/sample_files.h"
#include "synth/synth_sample.h"
#include "synth/tilted_panorama.h"
#include "read_file.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace pagc;
using namespace pagc::synth;

namespace {

RenderOptions size(int h, int samples = 1) {
  RenderOptions o;
  o.height = h;
  o.width = 2 * h;
  o.rgb_samples = samples;
  return o;
}

const std::vector<const char*> kFiles = {"rgb.png",    "depth.png",  "depth.npy",   "background.png", "irregular.png",
                                         "labels.png", "layout.txt", "layout.json", "meta.json"};

struct Stats {
  double floor_max = 0, floor_png_max = 0, ceil_max = 0, room_rel_max = 0, regular_abs_max = 0;
  long floor_px = 0, ceil_px = 0, room_px = 0, regular_px = 0, regular_beyond = 0, irregular_px = 0, label_bad = 0;
  long columns = 0, clean_columns = 0;
};

// Checks on one in-memory sample.
void check_sample(const SynthSample& s, Stats& st) {
  const int w = s.image.width, h = s.image.height;
  const double h_c = s.scene.camera_height, h_u = s.scene.ceiling_distance();
  const geometry::PrismDepth prism = geometry::render_room_depth(s.scene.plan, h_c, h_u, w, h);
  const geometry::TrigTables trig = geometry::make_trig_tables(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const double d = s.image.depth[i], df = static_cast<float>(d), sp = trig.sin_phi[y];
      ASSERT_TRUE(std::isfinite(d) && d > 0.0) << "pixel " << x << "," << y;
      const SurfaceClass c = s.image.label[i];
      if (c == SurfaceClass::Floor) {
        ++st.floor_px;
        st.floor_max = std::max(st.floor_max, std::abs(df * sp - h_c));
        const double mm = std::floor(df * 1000.0 + 0.5) / 1000.0;
        st.floor_png_max = std::max(st.floor_png_max, std::abs(mm * sp - h_c));
      }
      if (c == SurfaceClass::Ceiling && s.image.source[i] == HitSource::Room) {
        ++st.ceil_px;
        st.ceil_max = std::max(st.ceil_max, std::abs(-df * sp - h_u));
      }
      const bool bg = s.image.background[i], ir = s.gt.irregular[i];
      st.irregular_px += ir;
      ASSERT_EQ(s.gt.layout_depth[i], prism.depth[i]);
      if (s.image.source[i] == HitSource::Room) {
        ++st.room_px;
        st.room_rel_max = std::max(st.room_rel_max, std::abs(prism.depth[i] - d) / d);
        const SurfaceClass want = prism.label[i] == geometry::SurfaceLabel::Floor     ? SurfaceClass::Floor
                                  : prism.label[i] == geometry::SurfaceLabel::Ceiling ? SurfaceClass::Ceiling
                                                                                      : SurfaceClass::Wall;
        st.label_bad += want != c;
      }
      if (bg && !ir) {
        ++st.regular_px;
        st.regular_abs_max = std::max(st.regular_abs_max, std::abs(prism.depth[i] - df));
        if (s.image.source[i] != HitSource::Room) ++st.regular_beyond;
      }
    }
  // boundaries against the label switches, in columns that see nothing but the enclosed room
  for (int x = 0; x < w; ++x) {
    ++st.columns;
    bool clean = true;
    for (int y = 0; y < h && clean; ++y) clean = s.image.source[static_cast<size_t>(y) * w + x] == HitSource::Room;
    if (!clean) continue;
    ++st.clean_columns;
    int last_ceil = -1, first_floor = h;
    for (int y = 0; y < h; ++y) {
      const SurfaceClass c = s.image.label[static_cast<size_t>(y) * w + x];
      if (c == SurfaceClass::Ceiling) last_ceil = y;
      if (c == SurfaceClass::Floor && first_floor == h) first_floor = y;
    }
    // the sequence is ceiling*, wall+, floor*
    for (int y = 0; y < h; ++y) {
      const SurfaceClass c = s.image.label[static_cast<size_t>(y) * w + x];
      const SurfaceClass want = y <= last_ceil ? SurfaceClass::Ceiling : y >= first_floor ? SurfaceClass::Floor : SurfaceClass::Wall;
      ASSERT_EQ(c, want) << "column " << x << " row " << y;
    }
    const double yc = geometry::boundary_row(s.gt.columns.phi_ceil[x], h);
    const double yf = geometry::boundary_row(s.gt.columns.phi_floor[x], h);
    // pixel centres above y_c are ceiling, below y_f floor: y_c lies in (last_ceil, last_ceil + 1]
    EXPECT_GT(yc, last_ceil - 1e-9) << "column " << x;
    EXPECT_LE(yc, last_ceil + 1 + 1e-9) << "column " << x;
    EXPECT_GE(yf, first_floor - 1 - 1e-9) << "column " << x;
    EXPECT_LT(yf, first_floor + 1e-9) << "column " << x;
  }
}

// Checks on the files of one sample, with readers that share nothing with the writers but the
// documented formats.
void check_files(const std::string& dir, const SynthSample& s) {
  const int w = s.image.width, h = s.image.height;
  for (const char* f : kFiles) ASSERT_TRUE(fs::exists(dir + "/" + f)) << f;
  const nlohmann::json meta = nlohmann::json::parse(test::read_file(dir + "/meta.json"));
  const nlohmann::json layout = nlohmann::json::parse(test::read_file(dir + "/layout.json"));
  EXPECT_EQ(meta["seed"].get<uint64_t>(), s.scene.seed);
  EXPECT_EQ(meta["generator"], generator_version(s.scene.style));
  EXPECT_EQ(meta.contains("realistic"), s.scene.style == SynthStyle::Realistic);
  if (s.scene.style == SynthStyle::Realistic) {  // meta.json lists the realistic elements
    const nlohmann::json& r = meta["realistic"];
    EXPECT_EQ(r["lights"].size(), s.scene.lights.size());
    EXPECT_EQ(r["windows"].size(), s.scene.windows.size());
    EXPECT_EQ(r["closed_doors"].size(), s.scene.doors.size());
    EXPECT_EQ(r["wall_art"].size(), s.scene.art.size());
    EXPECT_EQ(r["objects"].size(), s.scene.props.size());
    EXPECT_EQ(r["rugs"].size(), s.scene.rugs.size());
    for (size_t i = 0; i < s.scene.props.size(); ++i)
      EXPECT_EQ(r["objects"][i]["box"]["lo"][1].get<double>(), s.scene.props[i].box.lo.y());
  }
  const double h_c = meta["camera_height_m"].get<double>(), h_u = meta["ceiling_distance_m"].get<double>();
  EXPECT_EQ(h_c, s.scene.camera_height);
  EXPECT_NEAR(meta["ceiling_height_m"].get<double>() - h_c, h_u, 1e-12);

  // HorizonNet corners
  const geometry::CornerLayout cor = geometry::read_cor_txt(dir + "/layout.txt", w, h);
  ASSERT_EQ(cor.corners.size(), s.scene.plan.size());
  ASSERT_EQ(cor.corners.size(), meta["corners"].get<size_t>());
  for (size_t k = 0; k < cor.corners.size(); ++k) {
    EXPECT_NEAR(cor.corners[k].x, s.gt.corners.corners[k].x, 5e-7);
    EXPECT_NEAR(cor.corners[k].y_ceil, s.gt.corners.corners[k].y_ceil, 5e-7);
    EXPECT_NEAR(cor.corners[k].y_floor, s.gt.corners.corners[k].y_floor, 5e-7);
    if (k > 0) EXPECT_GE(cor.corners[k].x, cor.corners[0].x);  // min-x first
  }
  const geometry::CornerLayout uv = geometry::from_uv_json(layout, w, h);
  ASSERT_EQ(uv.corners.size(), cor.corners.size());
  for (size_t k = 0; k < uv.corners.size(); ++k) EXPECT_NEAR(uv.corners[k].x, s.gt.corners.corners[k].x, 1e-9);
  EXPECT_NEAR(layout["z0"].get<double>() / std::abs(layout["z1"].get<double>()), h_u / h_c, 1e-12);
  // cor_2_1d boundaries of the corners read back = the first-hit boundaries of the plan (T3)
  const geometry::CornerBoundaries b = geometry::boundaries_from_corners(cor);
  double dphi = 0.0;
  for (int x = 0; x < w; ++x) {
    dphi = std::max(dphi, std::abs(b.phi_ceil[x] - s.gt.columns.phi_ceil[x]));
    dphi = std::max(dphi, std::abs(b.phi_floor[x] - s.gt.columns.phi_floor[x]));
    EXPECT_NEAR(layout["columns"]["phi_ceil_rad"][x].get<double>(), s.gt.columns.phi_ceil[x], 1e-6);
  }
  EXPECT_LT(dphi, 1e-6) << "cor_2_1d vs render_boundaries";

  // depth files
  const output::NpyArrayF32 npy = output::read_npy_f32(dir + "/depth.npy");
  ASSERT_EQ(npy.shape, (std::vector<int64_t>{h, w}));
  const cv::Mat png = cv::imread(dir + "/depth.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  const cv::Mat bg = cv::imread(dir + "/background.png", cv::IMREAD_UNCHANGED);
  const cv::Mat irr = cv::imread(dir + "/irregular.png", cv::IMREAD_UNCHANGED);
  const cv::Mat labels = cv::imread(dir + "/labels.png", cv::IMREAD_UNCHANGED);
  const cv::Mat rgb = cv::imread(dir + "/rgb.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bg.type(), CV_8UC1);
  ASSERT_EQ(irr.type(), CV_8UC1);
  ASSERT_EQ(labels.type(), CV_8UC1);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  ASSERT_EQ(rgb.cols, w);
  ASSERT_EQ(rgb.rows, h);

  // §5.2 from the files: D_b^GT from the corners read back, the true h_c and κ = h_u/h_c
  const geometry::FloorPlan plan = geometry::floor_plan_from_corners(cor, h_c);
  const geometry::PrismDepth db = geometry::render_room_depth(plan, h_c, h_u, w, h);
  long mismatch = 0, near_tie = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const double d = npy.values[i];
      const uint16_t mm = png.at<uint16_t>(y, x);
      ASSERT_EQ(mm, static_cast<uint16_t>(std::floor(d * 1000.0 + 0.5))) << x << "," << y;
      ASSERT_GT(mm, 0);
      const uint8_t b8 = bg.at<uint8_t>(y, x), i8 = irr.at<uint8_t>(y, x), l8 = labels.at<uint8_t>(y, x);
      ASSERT_TRUE(b8 == 0 || b8 == 255);
      ASSERT_TRUE(i8 == 0 || i8 == 255);
      ASSERT_EQ(b8 == 255, l8 != 0);  // background ⇔ wall/floor/ceiling label
      const bool rule = b8 == 255 && std::isfinite(d) && d > 0 && std::abs(db.depth[i] - d) > 0.05;
      if (std::abs(std::abs(db.depth[i] - d) - 0.05) < 1e-6) ++near_tie;
      else mismatch += rule != (i8 == 255);
    }
  EXPECT_EQ(mismatch, 0) << "irregular.png vs docs/spec/GEOMETRY.md 5.2 (" << near_tie << " pixels within 1e-6 m of tau skipped)";
  EXPECT_LE(near_tie, 2);
}

}  // namespace

TEST(SynthRender, GroundTruthIsSelfConsistent) {
  Stats st;
  test::TempDir tmp("pagc_synth_");
  auto run = [&](uint64_t seed, int height, SynthStyle style = SynthStyle::Realistic) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " at H " + std::to_string(height) + ", " + to_string(style));
    RoomGeneratorOptions g;
    g.style = style;
    const SynthSample s = make_synth_sample(seed, size(height), g);
    check_sample(s, st);
    const std::string dir = tmp.path().string() + "/" + std::to_string(seed) + "_" + std::to_string(height) + "_" +
                            to_string(style);
    write_synth_sample(dir, s);
    check_files(dir, s);
  };
  for (uint64_t seed = 0; seed < 16; ++seed) run(seed, 128);
  for (uint64_t seed : {100ULL, 101ULL, 102ULL, 103ULL}) run(seed, 256);
  for (uint64_t seed : {0ULL, 1ULL, 2ULL, 3ULL}) run(seed, 128, SynthStyle::Plain);
  std::printf("floor: %ld px, max |D sin(phi) - h_c| %.3g m (float), %.3g m (PNG mm)\n", st.floor_px, st.floor_max,
              st.floor_png_max);
  std::printf("room ceiling: %ld px, max |-D sin(phi) - h_u| %.3g m\n", st.ceil_px, st.ceil_max);
  std::printf("enclosed-room pixels: %ld, max |D_b - D|/D %.3g, label mismatches %ld\n", st.room_px, st.room_rel_max,
              st.label_bad);
  std::printf("regular background: %ld px (%ld beyond the layout within tau), max |D_b - D| %.3g m; irregular %ld px\n",
              st.regular_px, st.regular_beyond, st.regular_abs_max, st.irregular_px);
  std::printf("columns seeing only the enclosed room: %ld of %ld\n", st.clean_columns, st.columns);
  EXPECT_GT(st.floor_px, 0);
  EXPECT_LE(st.floor_max, 1e-4);
  EXPECT_LE(st.floor_png_max, 0.5e-3 + 1e-6);
  EXPECT_LE(st.ceil_max, 1e-4);
  EXPECT_LE(st.room_rel_max, 1e-4);
  EXPECT_EQ(st.label_bad, 0);
  EXPECT_LE(st.regular_abs_max, 0.05 + 1e-6);
  EXPECT_LT(st.regular_beyond, st.regular_px / 50);  // structures/recesses within tau are rare
  EXPECT_GT(st.irregular_px, 0);
  EXPECT_GT(st.clean_columns, st.columns / 10);
}

RoomGeneratorOptions realistic() {
  RoomGeneratorOptions g;
  g.style = SynthStyle::Realistic;
  return g;
}

TEST(SynthRender, SameSeedSameBytesDifferentSeedDiffers) {
  // Realistic rooms with the renderer's own encoding (--camera none) and with the simulated camera.
  for (CameraMode mode : {CameraMode::None, CameraMode::Phone}) {
    SCOPED_TRACE(to_string(mode));
    CameraOptions camera;
    camera.mode = mode;
    test::TempDir tmp("pagc_synth_");
    const RenderOptions o = size(64, 2);
    write_synth_sample(tmp.path().string() + "/a", make_synth_sample(7, o, realistic(), camera));
    write_synth_sample(tmp.path().string() + "/b", make_synth_sample(7, o, realistic(), camera));
    write_synth_sample(tmp.path().string() + "/c", make_synth_sample(8, o, realistic(), camera));
    for (const char* f : kFiles) {
      const std::string a = test::read_file(tmp.path().string() + "/a/" + f),
                        b = test::read_file(tmp.path().string() + "/b/" + f);
      EXPECT_FALSE(a.empty()) << f;
      EXPECT_EQ(a, b) << f;
    }
    for (const char* f : {"rgb.png", "depth.npy", "layout.txt", "meta.json"})
      EXPECT_NE(test::read_file(tmp.path().string() + "/a/" + f), test::read_file(tmp.path().string() + "/c/" + f))
          << f;
    // No temporaries left behind by the atomic writes.
    for (const auto& e : fs::directory_iterator(tmp.path().string() + "/a"))
      EXPECT_NE(e.path().filename().string()[0], '.');
  }
}

TEST(SynthRender, RealisticExposureIsNeitherBlackNorBlownOut) {
  // Linear radiance over 12 rooms: the median pixel in [0.08, 0.6], under 20 % of the pixels above
  // 1 (windows, lamps: a window next to the camera is most of a wall); the 8-bit
  // image is the gamma of the clipped linear one (±2 levels of dither and rounding).
  for (uint64_t seed = 40; seed < 52; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SynthSample s = make_synth_sample(seed, size(64, 1), realistic());
    const size_t n = s.image.depth.size();
    ASSERT_EQ(s.image.linear.size(), 3 * n);
    std::vector<float> lum(n);
    size_t over = 0;
    for (size_t i = 0; i < n; ++i) {
      const float* c = &s.image.linear[3 * i];
      lum[i] = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
      over += lum[i] > 1.0f;
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(c[k], 0.0f);
        const double want = 255.0 * std::pow(std::min(1.0, static_cast<double>(c[k])), 1.0 / 2.2);
        ASSERT_NEAR(s.image.rgb.rgb[3 * i + k], want, 2.0);
      }
    }
    std::nth_element(lum.begin(), lum.begin() + n / 2, lum.end());
    EXPECT_GE(lum[n / 2], 0.08);
    EXPECT_LE(lum[n / 2], 0.6);
    EXPECT_LT(over, n * 20 / 100);  // a window next to the camera fills much of the view
  }
}

TEST(SynthRender, LevelTiltedRenderMatchesTheRealisticPanorama) {
  // render_tilted_rgb with the identity shades like render_panorama in either style: the rays
  // differ only by the rounding of the angle round trip, so nearly every pixel is the same.
  const RenderOptions o = size(32, 2);
  const SynthSample s = make_synth_sample(12, o, realistic());
  const RgbImage tilted = render_tilted_rgb(s.scene, Eigen::Matrix3d::Identity(), o);
  ASSERT_EQ(tilted.rgb.size(), s.image.rgb.rgb.size());
  size_t off = 0;
  for (size_t i = 0; i < tilted.rgb.size(); ++i) off += std::abs(int(tilted.rgb[i]) - int(s.image.rgb.rgb[i])) > 3;
  EXPECT_LT(off, tilted.rgb.size() / 50);
}

TEST(SynthRender, SameRoomAtEveryResolution) {
  // The scene does not depend on the size: the depth of a coarse pixel centre equals the depth at
  // the same ray of a 3× finer rendering (2× finer has no common centres). θ and φ are computed
  // from different fractions, so they agree to rounding; a ray that grazes an edge may then hit
  // the other side of it (a handful of pixels).
  const SynthSample a = make_synth_sample(21, size(32), realistic()), b = make_synth_sample(21, size(96), realistic());
  int off = 0;
  double rel = 0.0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double da = a.image.depth[static_cast<size_t>(y) * 64 + x];
      const double db = b.image.depth[static_cast<size_t>(3 * y + 1) * 192 + 3 * x + 1];
      const double r = std::abs(da - db) / da;
      if (r > 1e-9) ++off;
      else rel = std::max(rel, r);
    }
  std::printf("max relative difference %.3g, %d of 2048 pixels off by more than 1e-9\n", rel, off);
  EXPECT_LE(off, 2);
}

TEST(SynthRender, TimePerSample) {
  // Realistic style at the budget sizes (docs/SYNTH.md: 256×128 ≤ 0.25 s, 512×256 ≤ 1 s on one
  // core), median of 5 rooms; printed, not asserted (the build machine is shared).
  for (int h : {128, 256}) {
    std::vector<double> render_ms, write_ms;
    test::TempDir tmp("pagc_synth_");
    for (int i = 0; i < 5; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const SynthSample s = make_synth_sample(500 + i, size(h, 2), realistic());
      const auto t1 = std::chrono::steady_clock::now();
      write_synth_sample(tmp.path().string() + "/" + std::to_string(i), s);
      const auto t2 = std::chrono::steady_clock::now();
      render_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      write_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    std::sort(render_ms.begin(), render_ms.end());
    std::sort(write_ms.begin(), write_ms.end());
    std::printf("%dx%d realistic (2x2 colour rays per pixel): render + GT %.0f ms (median of 5, %.0f..%.0f), write %.0f ms\n",
                2 * h, h, render_ms[2], render_ms[0], render_ms[4], write_ms[2]);
  }
}
