// The result writers of `pagc infer` (panorama/output/): every file is written into a fresh
// temporary directory and read back with an independent decoder (OpenCV, a hand parser, numpy
// when installed). Values are checked exactly where the format is exact (PNG levels, .npy bits,
// PLY colours) and with a stated tolerance where float32 rounding enters (PLY positions, rows).
// pagc-sanitize: file writers
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/error.h"
#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/geometry/room_measurements.h"
#include "base/atomic_file.h"
#include "panorama/output/depth_png.h"
#include "panorama/output/depth_preview.h"
#include "panorama/output/layout_json.h"
#include "panorama/output/layout_overlay.h"
#include "panorama/output/mask_png.h"
#include "panorama/output/npy_writer.h"
#include "panorama/output/point_cloud_ply.h"
#include "panorama/output/summary_json.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace pagc;
using namespace pagc::output;

namespace {

constexpr double kPi = 3.14159265358979323846;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

using pagc::test::TempDir;

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

uint32_t bits_of(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

float float_of(uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

// docs/spec/GEOMETRY.md §1.1/§1.2 written out here independently of panorama/geometry.
void expected_ray(int x, int y, int W, int H, double d[3]) {
  const double th = 2.0 * kPi * (x + 0.5) / W - kPi;
  const double ph = kPi * (y + 0.5) / H - kPi / 2.0;
  d[0] = std::cos(ph) * std::sin(th);
  d[1] = std::sin(ph);
  d[2] = std::cos(ph) * std::cos(th);
}

RgbImage test_image(int W, int H) {
  RgbImage img;
  img.width = W;
  img.height = H;
  img.rgb.resize(static_cast<size_t>(W) * H * 3);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      uint8_t* p = &img.rgb[(static_cast<size_t>(y) * W + x) * 3];
      p[0] = static_cast<uint8_t>(x * 7 + 3);
      p[1] = static_cast<uint8_t>(y * 11 + 5);
      p[2] = static_cast<uint8_t>((x * 13 + y * 17) ^ 0x5a);
    }
  return img;
}

// RGB at (x, y) of a PNG read back with OpenCV (BGR in memory).
std::array<uint8_t, 3> rgb_at(const cv::Mat& bgr, int x, int y) {
  const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
  return {c[2], c[1], c[0]};
}

template <class F>
void expect_error(F f, ErrorKind kind, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
  }
}

// The box room of docs/spec/GEOMETRY.md §4.1 at 1024×512: boundaries, HorizonNet-style corner logits and
// the decoded layout.
struct BoxLayout {
  static constexpr int W = 1024, H = 512;
  LayoutColumns columns;
  geometry::LayoutDecodeResult decoded;
  double h_c = 0;
};

BoxLayout box_layout() {
  BoxLayout b;
  const geometry::AnalyticRoom room = geometry::box_room();
  b.h_c = room.h_c;
  const geometry::ColumnBoundaries cb = geometry::render_boundaries(room.plan, room.h_c, room.h_u, b.W);
  const geometry::CornerLayout gt = geometry::corners_from_floor_plan(room.plan, room.h_c, room.h_u, b.W, b.H);
  std::vector<double> z(b.W), pc(b.W), pf(b.W);
  for (int x = 0; x < b.W; ++x) {
    double d = 1e9;
    for (const auto& k : gt.corners) {
      const double a = std::abs(x - k.x);
      d = std::min({d, a, b.W - a});
    }
    const double p = std::min(std::pow(0.96, d), 1.0 - 1e-6);
    z[x] = std::log(p / (1.0 - p));
  }
  b.columns.height = b.H;
  for (int x = 0; x < b.W; ++x) {
    b.columns.phi_ceil.push_back(static_cast<float>(cb.phi_ceil[x]));
    b.columns.phi_floor.push_back(static_cast<float>(cb.phi_floor[x]));
    b.columns.corner_logit.push_back(static_cast<float>(z[x]));
    pc[x] = b.columns.phi_ceil[x];
    pf[x] = b.columns.phi_floor[x];
  }
  b.decoded = geometry::decode_manhattan_layout(z.data(), pc.data(), pf.data(), b.W, b.H);
  return b;
}

bool have_numpy() {
  if (::access("/usr/bin/python3", X_OK) != 0) return false;
  return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// atomic_file

TEST(AtomicFile, WritesAndReplacesWithoutTemporaries) {
  TempDir dir;
  const std::string p = dir.file("a.bin");
  write_file_atomic(p, std::string("first"));
  write_file_atomic(p, std::string("second, longer"));
  const auto b = read_bytes(p);
  EXPECT_EQ(std::string(b.begin(), b.end()), "second, longer");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.bin"});
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  TempDir dir;
  const std::string p = dir.file("no/such/dir/depth.png");
  expect_error([&] { write_file_atomic(p, std::string("x")); }, ErrorKind::BadFile,
               {p, "No such file or directory"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, ParentIsAFileIsAClearError) {
  TempDir dir;
  write_file_atomic(dir.file("plain"), std::string("x"));
  const std::string p = dir.file("plain/out.json");
  expect_error([&] { write_file_atomic(p, std::string("y")); }, ErrorKind::BadFile, {p, "Not a directory"});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"plain"});
}

TEST(AtomicFile, TargetIsADirectoryLeavesNoTemporary) {
  TempDir dir;
  fs::create_directory(dir.file("sub"));
  fs::create_directory(dir.file("sub/inner"));
  const std::string p = dir.file("sub/inner");
  expect_error([&] { write_file_atomic(p, std::string("y")); }, ErrorKind::BadFile, {p, "rename"});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"sub"});
  std::vector<std::string> sub;
  for (const auto& e : fs::directory_iterator(dir.file("sub"))) sub.push_back(e.path().filename().string());
  EXPECT_EQ(sub, std::vector<std::string>{"inner"});
}

// A write that fails part-way (the file-size limit stands in for a full disk: write() returns
// EFBIG instead of ENOSPC) removes the temporary and keeps the old file intact.
TEST(AtomicFile, FailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  TempDir dir;
  const std::string p = dir.file("cloud.ply");
  write_file_atomic(p, std::string("old contents"));
  struct rlimit old_lim;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_lim), 0);
  struct rlimit lim = old_lim;
  lim.rlim_cur = 64 * 1024;
  auto* old_handler = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);
  std::string err;
  try {
    write_file_atomic(p, std::vector<uint8_t>(1 << 20, 0xab));
  } catch (const Error& e) {
    err = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_lim);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_NE(err.find(p), std::string::npos) << err;
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  EXPECT_NE(err.find("65536 of 1048576 bytes"), std::string::npos) << err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"cloud.ply"});
  const auto b = read_bytes(p);
  EXPECT_EQ(std::string(b.begin(), b.end()), "old contents");
}

// ---------------------------------------------------------------------------------------------
// .npy

// The literal bytes numpy 1.24 writes (np.save of a float32 C array): magic, version 1.0,
// header length 118 (0x76), the dict, numpy's growth spaces and padding to 128 bytes, '\n'.
TEST(Npy, HeaderBytesAreNumpys) {
  for (auto [h, w, dict_and_spaces] :
       {std::tuple<int, int, std::string>{2, 3, "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }" +
                                                    std::string(58, ' ')},
        std::tuple<int, int, std::string>{512, 1024,
                                          "{'descr': '<f4', 'fortran_order': False, 'shape': (512, 1024), }" +
                                              std::string(53, ' ')}}) {
    const std::vector<uint8_t> b = encode_npy_f32(std::vector<float>(static_cast<size_t>(h) * w, 1.0f), {h, w});
    ASSERT_EQ(b.size(), 128u + 4u * h * w);
    EXPECT_EQ(std::string(b.begin(), b.begin() + 10), std::string("\x93NUMPY\x01\x00\x76\x00", 10));
    EXPECT_EQ(std::string(b.begin() + 10, b.begin() + 128), dict_and_spaces + "\n");
    EXPECT_EQ((10 + (b[8] | b[9] << 8)) % 64, 0);
    EXPECT_EQ(std::vector<uint8_t>(b.begin() + 128, b.begin() + 132), (std::vector<uint8_t>{0, 0, 0x80, 0x3f}));
  }
  // 1-D and 0-D shapes use Python's tuple repr.
  const auto one = encode_npy_f32({1, 2, 3, 4, 5}, {5});
  EXPECT_NE(std::string(one.begin(), one.end()).find("'shape': (5,), }"), std::string::npos);
  const auto scalar = encode_npy_f32({7}, {});
  EXPECT_NE(std::string(scalar.begin(), scalar.end()).find("'shape': (), }"), std::string::npos);
  EXPECT_EQ(scalar.size() % 64, 4u);
}

TEST(Npy, RoundTripsBitExactly) {
  TempDir dir;
  const int W = 37, H = 19;
  std::vector<float> v(W * H);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-100.0f, 100.0f);
  for (auto& x : v) x = u(rng);
  v[0] = kNaN;
  v[1] = float_of(0x7fc12345u);  // NaN with a payload
  v[2] = -0.0f;
  v[3] = kInf;
  v[4] = -kInf;
  v[5] = std::numeric_limits<float>::denorm_min();
  v[6] = std::numeric_limits<float>::max();
  const std::string p = dir.file("depth.npy");
  write_npy_f32(p, v, W, H);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"depth.npy"});
  EXPECT_EQ(fs::file_size(p), 128u + 4u * W * H);
  const NpyArrayF32 r = read_npy_f32(p);
  EXPECT_EQ(r.shape, (std::vector<int64_t>{H, W}));
  ASSERT_EQ(r.values.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(bits_of(r.values[i]), bits_of(v[i])) << i;
  // Little-endian on disk, independently of the reader.
  const auto b = read_bytes(p);
  EXPECT_EQ(b[128 + 4 * 1 + 0], 0x45);
  EXPECT_EQ(b[128 + 4 * 1 + 3], 0x7f);
}

TEST(Npy, ReaderAcceptsNumpyVariants) {
  auto file = [](const std::string& dict, int major, const std::vector<float>& values) {
    std::string h = dict;
    const size_t lb = major == 1 ? 2 : 4;
    while ((6 + 2 + lb + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::vector<uint8_t> b = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<uint8_t>(major), 0};
    for (size_t i = 0; i < lb; ++i) b.push_back(static_cast<uint8_t>(h.size() >> (8 * i)));
    b.insert(b.end(), h.begin(), h.end());
    for (float f : values)
      for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(bits_of(f) >> (8 * i)));
    return b;
  };
  auto r = parse_npy_f32(file("{\"shape\": (2,3), \"fortran_order\": False, \"descr\": \"<f4\"}", 1,
                              {1, 2, 3, 4, 5, 6}),
                         "a");
  EXPECT_EQ(r.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(r.values, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  r = parse_npy_f32(file("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", 2, {1, 2, 3, 4}), "b");
  EXPECT_EQ(r.shape, (std::vector<int64_t>{4}));
  r = parse_npy_f32(file("{'descr': '<f4', 'fortran_order': False, 'shape': (), }", 3, {9}), "c");
  EXPECT_TRUE(r.shape.empty());
  EXPECT_EQ(r.values, (std::vector<float>{9}));
  r = parse_npy_f32(file("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 5), }", 1, {}), "d");
  EXPECT_EQ(r.shape, (std::vector<int64_t>{0, 5}));
  EXPECT_TRUE(r.values.empty());
}

TEST(Npy, ReaderRejectsWithClearMessages) {
  const std::vector<uint8_t> good = encode_npy_f32({1, 2, 3, 4, 5, 6}, {2, 3});
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
  auto with_dict = [&](const std::string& d) {
    std::vector<uint8_t> b = good;
    std::string h = d;
    h.resize(117, ' ');
    std::copy(h.begin(), h.end(), b.begin() + 10);
    return b;
  };
  auto rejects = [&](const std::vector<uint8_t>& b, const std::string& why) {
    expect_error([&] { parse_npy_f32(b, "x.npy"); }, ErrorKind::BadFile, {"x.npy", why});
  };
  EXPECT_EQ(parse_npy_f32(with_dict(dict), "x.npy").values.size(), 6u);
  std::vector<uint8_t> b = good;
  b[1] = 'X';
  rejects(b, "magic");
  b = good;
  b[6] = 4;
  rejects(b, "version 4.0");
  rejects(with_dict("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }"), "big-endian");
  rejects(with_dict("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }"), "'<f8' is not float32");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }"), "Fortran order");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 4), }"), "needs 32 bytes");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (6), }"), "not a tuple");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (2, -3), }"), "non-negative");
  rejects(with_dict("{'descr': '<f4', 'shape': (2, 3), }"), "lacks 'fortran_order'");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), 'x': 1}"), "unexpected key 'x'");
  rejects(with_dict("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (2, 3)}"), "twice");
  rejects(with_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), } junk"), "after the header");
  b = good;
  b.pop_back();
  rejects(b, "the file has 23");
  b = good;
  b.push_back(0);
  rejects(b, "the file has 25");
  b = good;
  b[127] = ' ';
  rejects(b, "newline");
  b = good;
  b[8] = 0xff;
  rejects(b, "runs past the end");
  rejects(std::vector<uint8_t>(good.begin(), good.begin() + 5), "magic");
  expect_error([] { read_npy_f32("/nonexistent/pagc.npy"); }, ErrorKind::BadFile,
               {"/nonexistent/pagc.npy", "No such file"});
}

TEST(Npy, WriterChecksSizes) {
  TempDir dir;
  const std::string p = dir.file("d.npy");
  expect_error([&] { write_npy_f32(p, std::vector<float>(10), 4, 3); }, ErrorKind::InvalidArgument,
               {p, "10 values", "4x3", "expected 12"});
  expect_error([&] { write_npy_f32(p, {}, 0, 3); }, ErrorKind::InvalidArgument, {p, "> 0"});
  EXPECT_TRUE(dir.entries().empty());
}

// numpy reads our file (shape, dtype, every bit) and its own np.save of the same array is the
// same file byte for byte; we read a file numpy wrote.
TEST(Npy, NumpyInterop) {
  if (!have_numpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is not installed";
  TempDir dir;
  const int W = 8, H = 3;
  std::vector<float> v(W * H);
  for (int i = 0; i < W * H; ++i) v[i] = 0.1f * i - 1.0f;
  v[5] = kNaN;
  v[6] = -kInf;
  write_npy_f32(dir.file("ours.npy"), v, W, H);
  std::ofstream(dir.file("check.py")) << R"(import sys, numpy as np
d = sys.argv[1]
a = np.load(d + '/ours.npy')
assert a.dtype == np.float32 and a.shape == (3, 8), (a.dtype, a.shape)
want = (np.arange(24, dtype=np.float32) * np.float32(0.1) - np.float32(1.0)).reshape(3, 8)
want.flat[5] = np.nan
want.flat[6] = -np.inf
assert np.array_equal(a.view(np.uint32), want.view(np.uint32)), (a, want)
np.save(d + '/theirs.npy', a)
assert open(d + '/theirs.npy', 'rb').read() == open(d + '/ours.npy', 'rb').read(), 'bytes differ'
np.save(d + '/numpy_wrote.npy', np.arange(12, dtype=np.float32).reshape(3, 4) / np.float32(7))
)";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + dir.file("check.py") + " " + dir.path().string()).c_str()), 0);
  const NpyArrayF32 r = read_npy_f32(dir.file("numpy_wrote.npy"));
  EXPECT_EQ(r.shape, (std::vector<int64_t>{3, 4}));
  for (int i = 0; i < 12; ++i) EXPECT_EQ(r.values[i], static_cast<float>(i) / 7.0f) << i;
}

// ---------------------------------------------------------------------------------------------
// depth PNG

// Rounding: v = ⌊D·1000 + ½⌋ computed in double from the float, clamped to [1, 65535]; non-finite
// or ≤ 0 → 0.
TEST(DepthPng, MillimetresAtKnownPixels) {
  TempDir dir;
  const int W = 5, H = 3;
  const std::vector<float> d = {1.5f,     2.0005f,   3.14159f, 0.0004f, 70.0f,   //
                                65.535f,  65.5349f,  kNaN,     0.0f,    -1.0f,   //
                                kInf,     -kInf,     0.001f,   10.0f,   0.0025f};
  // 2.0005f = 2.00049996…: 2000.49996 rounds down; 0.0004 m rounds to 0 and becomes 1;
  // 65.535f = 65.5350036… → 65535; 0.0025f = 0.00249999994… → 2.
  const std::vector<uint16_t> want = {1500, 2000, 3142, 1, 65535, 65535, 65535, 0, 0, 0, 0, 0, 1, 10000, 2};
  const std::string p = dir.file("depth.png");
  write_depth_png(p, d, W, H);
  const cv::Mat m = cv::imread(p, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.cols, W);
  EXPECT_EQ(m.rows, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) EXPECT_EQ(m.at<uint16_t>(y, x), want[y * W + x]) << "pixel " << x << "," << y;
  EXPECT_EQ(depth_to_u16(d, W, H), want);
  // Stanford2D3D scale: 512 per metre.
  DepthPngOptions s2d3d;
  s2d3d.units_per_metre = 512.0;
  EXPECT_EQ(depth_to_u16({1.5f, 0.001f, 200.0f}, 3, 1, s2d3d), (std::vector<uint16_t>{768, 1, 65535}));
}

TEST(DepthPng, RandomDepthsWithinHalfAMillimetre) {
  TempDir dir;
  const int W = 64, H = 32;
  std::vector<float> d(W * H);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.1f, 30.0f);
  for (auto& x : d) x = u(rng);
  write_depth_png(dir.file("d.png"), d, W, H);
  const cv::Mat m = cv::imread(dir.file("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  double worst = 0;
  for (int i = 0; i < W * H; ++i) {
    const uint16_t v = m.at<uint16_t>(i / W, i % W);
    ASSERT_EQ(v, static_cast<uint16_t>(std::floor(double(d[i]) * 1000.0 + 0.5)));
    worst = std::max(worst, std::abs(v / 1000.0 - d[i]));
  }
  EXPECT_LE(worst, 0.0005 + 1e-9);
}

TEST(DepthPng, BadSizesAndPathsThrowAndLeaveNothing) {
  TempDir dir;
  const std::string p = dir.file("depth.png");
  expect_error([&] { write_depth_png(p, std::vector<float>(6), 3, 3); }, ErrorKind::InvalidArgument,
               {p, "6 values", "expected 9"});
  DepthPngOptions bad;
  bad.units_per_metre = 0;
  expect_error([&] { write_depth_png(p, std::vector<float>(9), 3, 3, bad); }, ErrorKind::InvalidArgument,
               {p, "units_per_metre"});
  const std::string q = dir.file("missing/depth.png");
  expect_error([&] { write_depth_png(q, std::vector<float>(9, 1.0f), 3, 3); }, ErrorKind::BadFile,
               {q, "No such file or directory"});
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// depth preview

TEST(DepthPreview, FixedRangeLevelsAndInvalidPixels) {
  TempDir dir;
  const int W = 6, H = 2;
  const std::vector<float> d = {0.5f, 5.0f, 10.0f, 20.0f, kNaN, 0.0f,  //
                                2.5f, 7.5f, -3.0f, kInf,  1e-3f, 9.99f};
  DepthPreviewOptions o;
  o.max_depth_m = 10.0;
  const std::string p = dir.file("preview.png");
  const DepthPreviewRange r = write_depth_preview_png(p, d, W, H, o);
  EXPECT_EQ(r.lo_m, 0.0);
  EXPECT_EQ(r.hi_m, 10.0);
  EXPECT_EQ(r.valid_pixels, 8);
  const cv::Mat m = cv::imread(p, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_8UC3);
  ASSERT_EQ(m.cols, W);
  ASSERT_EQ(m.rows, H);
  // level = ⌊255·D/10 + ½⌋, clamped: 0.5 m → 13, 5 → 128, 10 and 20 → 255, 2.5 → 64, 7.5 → 191,
  // 1 mm → 0, 9.99 → 255 (254.745 rounds up).
  const std::vector<int> levels = {13, 128, 255, 255, -1, -1, 64, 191, -1, -1, 0, 255};
  for (int i = 0; i < W * H; ++i) {
    EXPECT_EQ(depth_preview_level(d[i], r), levels[i]) << i;
    const auto want = levels[i] < 0 ? std::array<uint8_t, 3>{0, 0, 0} : colormap_rgb(DepthColormap::Turbo, levels[i]);
    EXPECT_EQ(rgb_at(m, i % W, i / W), want) << "pixel " << i;
  }
  // Turbo runs from dark blue (level 0: OpenCV's table gives RGB 48, 18, 59) to dark red.
  EXPECT_EQ(colormap_rgb(DepthColormap::Turbo, 0), (std::array<uint8_t, 3>{48, 18, 59}));
  const auto far = colormap_rgb(DepthColormap::Turbo, 255);
  EXPECT_GT(far[0], 100);
  EXPECT_LT(far[2], 20);
}

TEST(DepthPreview, PercentileRange) {
  const int W = 100, H = 1;
  std::vector<float> d(W);
  for (int i = 0; i < W; ++i) d[i] = 1.0f + i;  // 1..100 m
  d[0] = kNaN;                                   // 99 valid values 2..100
  const DepthPreviewRange r = depth_preview_range(d, W, H);
  // numpy-linear percentiles of 2..100 (n = 99): P2 at position 1.96 → 3.96, P98 at 96.04 → 98.04.
  EXPECT_NEAR(r.lo_m, 3.96, 1e-12);
  EXPECT_NEAR(r.hi_m, 98.04, 1e-12);
  EXPECT_EQ(r.valid_pixels, 99);
  EXPECT_EQ(depth_preview_level(2.0f, r), 0);
  EXPECT_EQ(depth_preview_level(100.0f, r), 255);
  EXPECT_EQ(depth_preview_level(52.0f, r), 130);  // t = 48.04/94.08 = 0.5106: 130.2
  // A constant map gets the middle level; Inferno's colours come from OpenCV's table.
  DepthPreviewOptions inferno;
  inferno.colormap = DepthColormap::Inferno;
  const RgbImage img = colourise_depth(std::vector<float>(4, 3.0f), 2, 2, inferno);
  ASSERT_EQ(img.rgb.size(), 12u);
  const auto mid = colormap_rgb(DepthColormap::Inferno, 128);
  EXPECT_EQ((std::array<uint8_t, 3>{img.rgb[9], img.rgb[10], img.rgb[11]}), mid);
  EXPECT_NE(mid, colormap_rgb(DepthColormap::Turbo, 128));
}

// ---------------------------------------------------------------------------------------------
// PLY point cloud

struct PlyFile {
  std::vector<std::string> header;
  int64_t vertices = -1;
  std::vector<uint8_t> body;
};

PlyFile parse_ply(const std::vector<uint8_t>& b) {
  PlyFile f;
  size_t i = 0;
  while (i < b.size()) {
    size_t j = i;
    while (j < b.size() && b[j] != '\n') ++j;
    const std::string line(b.begin() + i, b.begin() + j);
    f.header.push_back(line);
    i = j + 1;
    if (line.rfind("element vertex ", 0) == 0) f.vertices = std::stoll(line.substr(15));
    if (line == "end_header") break;
  }
  f.body.assign(b.begin() + std::min(i, b.size()), b.end());
  return f;
}

float f32_le(const uint8_t* p) {
  return float_of(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24);
}

// Positions within 2e-7·D per component (float32 rounding of a double product; |d| ≤ 1).
TEST(PointCloudPly, HeaderCountsPositionsAndColours) {
  TempDir dir;
  const int W = 32, H = 16;
  const RgbImage img = test_image(W, H);
  std::vector<float> d(W * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) d[y * W + x] = 0.5f + 0.37f * x + 0.11f * y;
  d[0] = kNaN;
  d[5] = 0.0f;
  d[W + 3] = -2.0f;
  d[2 * W + 7] = kInf;
  d[3 * W] = -kInf;
  const int64_t valid = W * H - 5;
  const std::string p = dir.file("cloud.ply");
  EXPECT_EQ(write_point_cloud_ply(p, d, img), valid);
  const PlyFile f = parse_ply(read_bytes(p));
  ASSERT_GE(f.header.size(), 10u);
  EXPECT_EQ(f.header[0], "ply");
  EXPECT_EQ(f.header[1], "format binary_little_endian 1.0");
  EXPECT_EQ(f.vertices, valid);
  const std::vector<std::string> props(f.header.end() - 7, f.header.end());
  EXPECT_EQ(props, (std::vector<std::string>{"property float x", "property float y", "property float z",
                                             "property uchar red", "property uchar green", "property uchar blue",
                                             "end_header"}));
  ASSERT_EQ(f.body.size(), static_cast<size_t>(valid) * 15);
  const uint8_t* v = f.body.data();
  double worst = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float D = d[y * W + x];
      if (!(std::isfinite(D) && D > 0)) continue;
      double r[3];
      expected_ray(x, y, W, H, r);
      double norm2 = 0;
      for (int c = 0; c < 3; ++c) {
        const float got = f32_le(v + 4 * c);
        worst = std::max(worst, std::abs(got - D * r[c]) / D);
        norm2 += double(got) * got;
      }
      EXPECT_NEAR(std::sqrt(norm2), D, 4e-7 * D) << "range, not z-depth, at " << x << "," << y;
      const uint8_t* rgb = &img.rgb[(static_cast<size_t>(y) * W + x) * 3];
      ASSERT_EQ(v[12], rgb[0]);
      ASSERT_EQ(v[13], rgb[1]);
      ASSERT_EQ(v[14], rgb[2]);
      v += 15;
    }
  EXPECT_LE(worst, 2e-7);
  // Spot checks of the frame (§1.2): pixel (1, 0) is the first valid vertex (top row: y < 0, up);
  // pixel (24, 8) is below the horizon (y > 0) and right of forward (θ = 2π·24.5/32 − π > 0: x > 0).
  EXPECT_LT(f32_le(f.body.data() + 4), 0.0f);
  const int64_t idx = [&] {
    int64_t k = 0;
    for (int i = 0; i < 8 * W + 24; ++i) k += std::isfinite(d[i]) && d[i] > 0;
    return k;
  }();
  const uint8_t* q = f.body.data() + 15 * idx;
  const float D = d[8 * W + 24];
  const double th = 2 * kPi * 24.5 / 32 - kPi, ph = kPi * 8.5 / 16 - kPi / 2;
  EXPECT_NEAR(f32_le(q), D * std::cos(ph) * std::sin(th), 2e-7 * D);
  EXPECT_NEAR(f32_le(q + 4), D * std::sin(ph), 2e-7 * D);
  EXPECT_NEAR(f32_le(q + 8), D * std::cos(ph) * std::cos(th), 2e-7 * D);
  EXPECT_GT(f32_le(q), 0.0f);
  EXPECT_GT(f32_le(q + 4), 0.0f);
}

TEST(PointCloudPly, StrideAndMaxDepth) {
  const int W = 16, H = 8;
  const RgbImage img = test_image(W, H);
  std::vector<float> d(W * H);
  for (int i = 0; i < W * H; ++i) d[i] = 0.25f * (i % 13);  // 0 at i % 13 == 0
  PointCloudOptions o;
  o.stride = 3;
  o.max_depth_m = 2.0;
  int64_t want = 0;
  std::vector<int> kept;
  for (int y = 0; y < H; y += 3)
    for (int x = 0; x < W; x += 3) {
      const float D = d[y * W + x];
      if (D > 0 && D <= 2.0f) {
        ++want;
        kept.push_back(y * W + x);
      }
    }
  int64_t n = -1;
  const PlyFile f = parse_ply(encode_point_cloud_ply(d, img, o, &n));
  EXPECT_EQ(n, want);
  EXPECT_EQ(f.vertices, want);
  ASSERT_EQ(f.body.size(), static_cast<size_t>(want) * 15);
  for (size_t k = 0; k < kept.size(); ++k) {
    const int i = kept[k];
    double r[3];
    expected_ray(i % W, i / W, W, H, r);
    EXPECT_NEAR(f32_le(f.body.data() + 15 * k + 8), d[i] * r[2], 2e-7 * d[i]) << i;
    EXPECT_EQ(f.body[15 * k + 12], img.rgb[3 * i]) << i;
  }
}

TEST(PointCloudPly, PoleMasksLeaveOutRowsNearTheZenithAndNadir) {
  // 8 rows 22.5° apart, centres 11.25° off the poles: zenith 30° masks row 0 (11.25°; row 1 is
  // at 33.75°), nadir 40° masks rows 7 and 6 (11.25°, 33.75°).
  const int W = 16, H = 8;
  const RgbImage img = test_image(W, H);
  const std::vector<float> d(W * H, 2.0f);
  PointCloudOptions o;
  o.mask.zenith_deg = 30.0;
  o.mask.nadir_deg = 40.0;
  const PlyFile f = parse_ply(encode_point_cloud_ply(d, img, o));
  EXPECT_EQ(f.vertices, 5 * W);  // rows 1..5
  ASSERT_EQ(f.body.size(), static_cast<size_t>(5 * W) * 15);
  double r[3];
  expected_ray(0, 1, W, H, r);  // the first vertex is row 1's first pixel
  EXPECT_NEAR(f32_le(f.body.data() + 4), 2.0 * r[1], 1e-6);
  const std::string text(reinterpret_cast<const char*>(encode_point_cloud_ply(d, img).data()), 400);
  EXPECT_NE(text.find("comment pagc axes: metres, camera at the origin, x right, y DOWN"), std::string::npos);
  o.mask.nadir_deg = 180.0;
  expect_error([&] { encode_point_cloud_ply(d, img, o); }, ErrorKind::InvalidArgument, {"pole mask"});
}

TEST(PointCloudPly, BadInputsThrowAndLeaveNothing) {
  TempDir dir;
  const std::string p = dir.file("cloud.ply");
  const RgbImage img = test_image(8, 4);
  expect_error([&] { write_point_cloud_ply(p, std::vector<float>(31, 1.0f), img); }, ErrorKind::InvalidArgument,
               {p, "31 values", "expected 32"});
  RgbImage torn = img;
  torn.rgb.pop_back();
  expect_error([&] { write_point_cloud_ply(p, std::vector<float>(32, 1.0f), torn); }, ErrorKind::InvalidArgument,
               {p, "not a multiple of 3"});
  PointCloudOptions o;
  o.stride = 0;
  expect_error([&] { write_point_cloud_ply(p, std::vector<float>(32, 1.0f), img, o); },
               ErrorKind::InvalidArgument, {p, "stride"});
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// layout JSON

TEST(LayoutJson, HorizonNetFieldsColumnsAndDecode) {
  TempDir dir;
  const BoxLayout b = box_layout();
  ASSERT_TRUE(b.decoded.valid) << b.decoded.note;
  const std::string p = dir.file("layout.json");
  write_layout_json(p, b.columns, &b.decoded, b.h_c);
  std::ifstream in(p);
  const nlohmann::json j = nlohmann::json::parse(in);

  // HorizonNet's inference format, exactly what LayoutDecodeResult::uv_json() gives.
  const nlohmann::json uv = b.decoded.uv_json();
  EXPECT_EQ(j.at("z0"), uv.at("z0"));
  EXPECT_EQ(j.at("z1"), uv.at("z1"));
  EXPECT_EQ(j.at("uv"), uv.at("uv"));
  ASSERT_EQ(j.at("uv").size(), 8u);  // 4 corners, ceiling then floor point
  const geometry::CornerLayout back = geometry::from_uv_json(j, b.W, b.H);
  ASSERT_EQ(back.corners.size(), b.decoded.corners.corners.size());
  for (size_t k = 0; k < back.corners.size(); ++k) {
    EXPECT_NEAR(back.corners[k].x, b.decoded.corners.corners[k].x, 1e-9);
    EXPECT_NEAR(back.corners[k].y_floor, b.decoded.corners.corners[k].y_floor, 1e-9);
  }

  EXPECT_EQ(j.at("format"), "pagc-layout/1");
  EXPECT_EQ(j.at("width"), b.W);
  EXPECT_EQ(j.at("height"), b.H);
  const auto& c = j.at("columns");
  for (const char* k : {"phi_ceil_rad", "phi_floor_rad", "ceil_row", "floor_row", "corner_prob"})
    ASSERT_EQ(c.at(k).size(), static_cast<size_t>(b.W)) << k;
  for (int x = 0; x < b.W; ++x) {
    // Radians read back as the very same float32; rows within float32 rounding (≤ 3e-5 px at
    // rows < 512); corner probability within 1e-7.
    EXPECT_EQ(static_cast<float>(c["phi_ceil_rad"][x].get<double>()), b.columns.phi_ceil[x]) << x;
    EXPECT_EQ(static_cast<float>(c["phi_floor_rad"][x].get<double>()), b.columns.phi_floor[x]) << x;
    const double yc = b.H * (double(b.columns.phi_ceil[x]) / kPi + 0.5) - 0.5;
    const double yf = b.H * (double(b.columns.phi_floor[x]) / kPi + 0.5) - 0.5;
    EXPECT_NEAR(c["ceil_row"][x].get<double>(), yc, 3e-5) << x;
    EXPECT_NEAR(c["floor_row"][x].get<double>(), yf, 3e-5) << x;
    EXPECT_NEAR(c["corner_prob"][x].get<double>(), 1.0 / (1.0 + std::exp(-double(b.columns.corner_logit[x]))),
                1e-7);
  }
  const auto& d = j.at("decode");
  EXPECT_EQ(d.at("valid"), true);
  EXPECT_EQ(d.at("cuboid"), b.decoded.cuboid);
  EXPECT_EQ(d.at("peaks").get<std::vector<int>>(), b.decoded.peaks);
  EXPECT_NEAR(d.at("kappa").get<double>(), 1.3 / 1.5, 1e-4);
  ASSERT_EQ(d.at("corners").size(), 4u);
  EXPECT_NEAR(d["corners"][0][0].get<double>(), b.decoded.corners.corners[0].x, 1e-4);
  // The box is 4 m × 5 m: the metric floor plan spans that within 1 cm (layout at float32).
  EXPECT_EQ(j.at("camera_height_m"), b.h_c);
  ASSERT_EQ(j.at("floor_plan_m").size(), 4u);
  double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
  for (const auto& v : j["floor_plan_m"]) {
    xmin = std::min(xmin, v[0].get<double>());
    xmax = std::max(xmax, v[0].get<double>());
    zmin = std::min(zmin, v[1].get<double>());
    zmax = std::max(zmax, v[1].get<double>());
  }
  EXPECT_NEAR(xmax - xmin, 4.0, 0.01);
  EXPECT_NEAR(zmax - zmin, 5.0, 0.01);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"layout.json"});
}

TEST(LayoutJson, ColumnsOnlyNonFiniteAndBadSizes) {
  LayoutColumns c;
  c.height = 8;
  c.phi_ceil = {-0.5f, kNaN, -0.25f, -0.75f};
  c.phi_floor = {0.5f, 0.25f, kInf, 0.75f};
  const nlohmann::ordered_json j = make_layout_json(c);
  EXPECT_FALSE(j.contains("uv"));
  EXPECT_FALSE(j.contains("z1"));
  EXPECT_FALSE(j.contains("decode"));
  EXPECT_FALSE(j["columns"].contains("corner_prob"));
  EXPECT_TRUE(j["columns"]["phi_ceil_rad"][1].is_null());
  EXPECT_TRUE(j["columns"]["ceil_row"][1].is_null());
  EXPECT_TRUE(j["columns"]["floor_row"][2].is_null());
  EXPECT_EQ(j["columns"]["phi_ceil_rad"][0].get<double>(), -0.5);
  // y = 8(−0.5/π + 0.5) − 0.5 = 2.2267605…
  EXPECT_NEAR(j["columns"]["ceil_row"][0].get<double>(), 8 * (-0.5 / kPi + 0.5) - 0.5, 1e-6);
  TempDir dir;
  const std::string p = dir.file("layout.json");
  c.phi_floor.pop_back();
  expect_error([&] { write_layout_json(p, c); }, ErrorKind::InvalidArgument, {p, "phi_floor has 3"});
  c.phi_floor.push_back(0.5f);
  c.corner_logit = {1.0f};
  expect_error([&] { write_layout_json(p, c); }, ErrorKind::InvalidArgument, {p, "corner_logit has 1"});
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// layout overlay

TEST(LayoutOverlay, BoundaryAndCornerPixelsAreColoured) {
  TempDir dir;
  const BoxLayout b = box_layout();
  RgbImage img;
  img.width = b.W;
  img.height = b.H;
  img.rgb.assign(static_cast<size_t>(b.W) * b.H * 3, 90);
  LayoutOverlayOptions o;
  o.thickness = 1;
  const std::string p = dir.file("overlay.png");
  write_layout_overlay_png(p, img, b.columns, &b.decoded.corners, o);
  const cv::Mat m = cv::imread(p, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_8UC3);
  ASSERT_EQ(m.cols, b.W);
  ASSERT_EQ(m.rows, b.H);
  const std::array<uint8_t, 3> grey{90, 90, 90};
  for (int x = 0; x < b.W; ++x) {
    const int yc = static_cast<int>(std::lround(b.H * (double(b.columns.phi_ceil[x]) / kPi + 0.5) - 0.5));
    const int yf = static_cast<int>(std::lround(b.H * (double(b.columns.phi_floor[x]) / kPi + 0.5) - 0.5));
    ASSERT_EQ(rgb_at(m, x, yc), o.ceiling_rgb) << "ceiling at column " << x;
    ASSERT_EQ(rgb_at(m, x, yf), o.floor_rgb) << "floor at column " << x;
  }
  // Corner columns: vertical segment from the corner's ceiling row to its floor row.
  std::vector<int> corner_cols;
  for (const auto& k : b.decoded.corners.corners) {
    const int x = static_cast<int>(std::lround(k.x));
    corner_cols.push_back(x);
    for (int y = static_cast<int>(std::ceil(k.y_ceil)) + 3; y <= static_cast<int>(k.y_floor) - 3; ++y)
      ASSERT_EQ(rgb_at(m, x, y), o.corner_rgb) << "corner column " << x << " row " << y;
  }
  // Away from every line the image is untouched: the horizon row at columns ≥ 3 px from a corner.
  for (int x = 0; x < b.W; ++x) {
    bool near = false;
    for (int cx : corner_cols) near |= std::abs(cx - x) < 3 || std::abs(cx - x) > b.W - 3;
    if (!near) ASSERT_EQ(rgb_at(m, x, b.H / 2), grey) << x;
  }
}

TEST(LayoutOverlay, ScalesToTheImageAndChecksSizes) {
  // Columns of a 16-wide layout drawn on a 32×16 image: column x sits at image column 2x + ½
  // (which of the two pixels it rounds to is left open here), rows for the image's height.
  LayoutColumns c;
  c.height = 8;
  for (int x = 0; x < 16; ++x) {
    c.phi_ceil.push_back(-0.6f);
    c.phi_floor.push_back(x < 2 ? 0.3f : 0.7f);
  }
  c.phi_ceil[5] = kNaN;  // breaks the ceiling line at that column
  RgbImage img;
  img.width = 32;
  img.height = 16;
  img.rgb.assign(32 * 16 * 3, 0);
  LayoutOverlayOptions o;
  o.thickness = 1;
  const RgbImage out = draw_layout_overlay(img, c, nullptr, o);
  auto at = [&](int x, int y) {
    const uint8_t* p = &out.rgb[(static_cast<size_t>(y) * 32 + x) * 3];
    return std::array<uint8_t, 3>{p[0], p[1], p[2]};
  };
  const std::array<uint8_t, 3> black{0, 0, 0};
  const int yc = static_cast<int>(std::lround(16 * (-0.6 / kPi + 0.5) - 0.5));  // 4.44 → 4
  const int yf = static_cast<int>(std::lround(16 * (0.7 / kPi + 0.5) - 0.5));   // 11.06 → 11
  const int yf0 = static_cast<int>(std::lround(16 * (0.3 / kPi + 0.5) - 0.5));  // 9.03 → 9
  EXPECT_EQ(at(1, yc), o.ceiling_rgb);  // on the segment of columns 0–1 (image 0/1 to 2/3)
  EXPECT_EQ(at(8, yc), o.ceiling_rgb);  // columns 3–4 (image 6/7 to 8/9)
  EXPECT_EQ(at(11, yc), black);         // column 5 is NaN: no segments 4–5 and 5–6
  EXPECT_EQ(at(10, yc), black);
  EXPECT_EQ(at(30, yf), o.floor_rgb);   // columns 14–15
  EXPECT_EQ(at(1, yf0), o.floor_rgb);   // columns 0–1
  // No join across the seam: a segment from column 15 (row 11) to column 0 (row 9) would cross
  // the whole image through row 10.
  for (int x = 6; x < 26; ++x) EXPECT_EQ(at(x, 10), black) << x;
  img.rgb.pop_back();
  expect_error([&] { draw_layout_overlay(img, c, nullptr, o); }, ErrorKind::InvalidArgument,
               {"not a multiple of 3"});
  TempDir dir;
  const std::string p = dir.file("overlay.png");
  img.rgb.resize(32 * 15 * 3);
  expect_error([&] { write_layout_overlay_png(p, img, c); }, ErrorKind::InvalidArgument, {p, "expected 512"});
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// masks and the fusion weight

TEST(MaskPng, SigmoidAndProbabilityLevels) {
  TempDir dir;
  // Level = ⌊255·p + ½⌋: σ(1) = 0.7310586 → 186.42 → 186; σ(−1) → 68.58 → 69; σ(10) → 254.988
  // → 255; σ(−10) = 4.54e-5 → 0; NaN → 0.
  const std::vector<float> z = {-kInf, -10.0f, -1.0f, 0.0f, 1.0f, 10.0f, kInf, kNaN};
  const std::vector<uint8_t> zl = {0, 0, 69, 128, 186, 255, 255, 0};
  write_logit_png(dir.file("bg.png"), z, 4, 2);
  const std::vector<float> w = {0.0f, 0.5f, 1.0f, -0.2f, 1.3f, kNaN, 0.25f, 0.75f};
  const std::vector<uint8_t> wl = {0, 128, 255, 0, 255, 0, 64, 191};
  write_probability_png(dir.file("w.png"), w, 4, 2);
  for (auto [name, want] : {std::pair{"bg.png", zl}, std::pair{"w.png", wl}}) {
    const cv::Mat m = cv::imread(dir.file(name), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(m.type(), CV_8UC1) << name;
    ASSERT_EQ(m.cols, 4);
    ASSERT_EQ(m.rows, 2);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(m.at<uint8_t>(i / 4, i % 4), want[i]) << name << " pixel " << i;
  }
  const std::string p = dir.file("sub/ir.png");
  expect_error([&] { write_logit_png(p, z, 4, 2); }, ErrorKind::BadFile, {p, "No such file or directory"});
  expect_error([&] { write_logit_png(dir.file("x.png"), z, 2, 2); }, ErrorKind::InvalidArgument, {"x.png", "expected 4"});
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"bg.png", "w.png"}));
}

// ---------------------------------------------------------------------------------------------
// summary JSON

TEST(SummaryJson, FieldsOrderAndOmissions) {
  TempDir dir;
  InferenceSummary s;
  s.image_path = "room.jpg";
  s.image_width = 2048;
  s.image_height = 1024;
  s.input_width = 1024;
  s.input_height = 512;
  s.model_path = "pagcnet.safetensors";
  s.device = "llvmpipe (CPU)";
  Result r;  // what the inference produced: the heights, their sources, the layout
  r.camera_height = 1.55;
  r.pose_camera_height = 1.5;
  r.geometric_camera_height = 1.6;
  r.height_source = geometry::HeightSource::Fused;
  r.columns_used = 812;
  r.ceiling_distance = 1.3;
  r.kappa = 0.8387;
  r.geometric_ceiling_distance = std::numeric_limits<double>::quiet_NaN();
  r.ceiling_source = geometry::CeilingSource::Kappa;
  r.layout.emplace().decoded.valid = true;
  r.layout->decoded.corners.corners.resize(4);
  r.used_polygon = true;
  s.layout_mode = "manhattan";
  s.timings_ms = {{"decode", 12.5}, {"network", 830.0}, {"geometry", 3.25}};
  s.total_ms = 846.0;
  s.outputs = {{"depth_png", "out/room_depth.png"}, {"layout_json", "out/room_layout.json"}};
  s.warnings = {"image resized from 2048x1024"};
  s.extra = {{"seed", 7}};
  const std::string p = dir.file("summary.json");
  write_summary_json(p, s, &r);
  std::ifstream in(p);
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
  EXPECT_EQ(j["format"], "pagc-summary/1");
  EXPECT_EQ(j["image"]["path"], "room.jpg");
  EXPECT_EQ(j["image"]["width"], 2048);
  EXPECT_EQ(j["input"]["height"], 512);
  EXPECT_EQ(j["model"]["path"], "pagcnet.safetensors");
  EXPECT_FALSE(j["model"].contains("variant"));
  EXPECT_EQ(j["device"], "llvmpipe (CPU)");
  EXPECT_EQ(j["camera_height_m"]["value"], 1.55);
  EXPECT_EQ(j["camera_height_m"]["pose"], 1.5);
  EXPECT_EQ(j["camera_height_m"]["geometry"], 1.6);
  EXPECT_EQ(j["camera_height_m"]["source"], "fused");
  EXPECT_EQ(j["camera_height_m"]["valid_columns"], 812);
  EXPECT_EQ(j["ceiling_distance_m"]["value"], 1.3);
  EXPECT_TRUE(j["ceiling_distance_m"]["geometry"].is_null());  // set but NaN
  EXPECT_FALSE(j["ceiling_distance_m"].contains("pose"));      // unset
  EXPECT_EQ(j["layout"]["corners"], 4);
  EXPECT_EQ(j["layout"]["valid"], true);
  EXPECT_FALSE(j["layout"].contains("note"));  // empty
  std::vector<std::string> stages;
  for (const auto& [k, v] : j["timings_ms"].items()) stages.push_back(k);
  EXPECT_EQ(stages, (std::vector<std::string>{"decode", "network", "geometry", "total"}));
  EXPECT_EQ(j["timings_ms"]["geometry"], 3.25);
  EXPECT_EQ(j["outputs"]["layout_json"], "out/room_layout.json");
  EXPECT_EQ(j["warnings"][0], "image resized from 2048x1024");
  EXPECT_EQ(j["extra"]["seed"], 7);
  EXPECT_EQ(j["extra"]["used_polygon"], true);
  EXPECT_FALSE(j.contains("metric_scale"));

  // Rescaled to a known camera height: the groups report the network's estimates, not the
  // rescaled result's.
  InferenceSummary scaled = s;
  scaled.scale_factor = 1.2;
  scaled.scale_camera_height_given_m = 1.86;
  scaled.network_heights = height_estimates(r);
  Result rescaled = r;
  rescaled.camera_height = 1.86;
  const nlohmann::ordered_json k = make_summary_json(scaled, &rescaled);
  EXPECT_EQ(k["camera_height_m"]["value"], 1.55);
  EXPECT_EQ(k["metric_scale"]["camera_height_estimated_m"], 1.55);
  EXPECT_EQ(k["metric_scale"]["camera_height_given_m"], 1.86);

  const nlohmann::ordered_json empty = make_summary_json(InferenceSummary{}, nullptr);
  EXPECT_EQ(empty.dump(), "{\"format\":\"pagc-summary/1\"}");
  const std::string q = dir.file("nope/summary.json");
  expect_error([&] { write_summary_json(q, s, &r); }, ErrorKind::BadFile, {q});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"summary.json"});
}

TEST(SummaryJson, RoomGroupWithAxesAndCorners) {
  const geometry::AnalyticRoom box = geometry::box_room();
  InferenceSummary s;
  s.scale_factor = 1.25;
  s.scale_camera_height_given_m = 1.5;
  s.network_heights.emplace().camera_height = 1.2;
  Result rescaled;
  rescaled.camera_height = 1.5;
  s.room = geometry::measure_room(box.plan, box.h_c, box.h_u);
  const nlohmann::ordered_json j = make_summary_json(s, &rescaled);
  EXPECT_EQ(j["metric_scale"]["factor"], 1.25);
  EXPECT_EQ(j["metric_scale"]["camera_height_given_m"], 1.5);
  EXPECT_EQ(j["metric_scale"]["camera_height_estimated_m"], 1.2);
  const auto& r = j["room"];
  EXPECT_NE(r["axes"].get<std::string>().find("y down"), std::string::npos);
  EXPECT_NEAR(r["ceiling_height_m"].get<double>(), 2.8, 1e-12);
  EXPECT_NEAR(r["floor_area_m2"].get<double>(), 20.0, 1e-12);
  EXPECT_NEAR(r["perimeter_m"].get<double>(), 18.0, 1e-12);
  ASSERT_EQ(r["wall_lengths_m"].size(), 4u);
  EXPECT_NEAR(r["wall_lengths_m"][1].get<double>(), 5.0, 1e-12);
  ASSERT_EQ(r["floor_corners_m"].size(), 4u);
  EXPECT_EQ(r["floor_corners_m"][2], nlohmann::ordered_json::parse("[2.8, 1.5, 3.1]"));
  EXPECT_EQ(r["ceiling_corners_m"][0], nlohmann::ordered_json::parse("[-1.2, -1.3, -1.9]"));
}
