// Room-layout file readers on good and bad input: HorizonNet corner text (parse_cor_txt /
// read_cor_txt), HorizonNet inference JSON (from_uv_json), MatterportLayout and ZInD JSON. Every
// refusal is an Error(BadFile) with one line naming the file and, for text, the line.
// pagc-sanitize: file parser
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <string>

#include "base/error.h"
#include "panorama/geometry/dataset_layouts.h"
#include "panorama/geometry/layout_corners.h"

using namespace pagc;
using namespace pagc::geometry;

namespace {

const char* kCuboid = "3 10\n3 22\n19 9\n19 23\n\n35 10\n35 22\n51 9.5\n51 22.5\n";

template <typename F>
std::string error_of(F&& f, ErrorKind want = ErrorKind::BadFile) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), want) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

#define EXPECT_COR_FAILS(text, part)                                                  \
  do {                                                                                \
    const std::string m_ = error_of([&] { parse_cor_txt(text, 64, 32, "c.txt"); });   \
    EXPECT_NE(m_.find("corner file c.txt"), std::string::npos) << m_;                 \
    EXPECT_NE(m_.find(part), std::string::npos) << "message: " << m_;                 \
  } while (0)

}  // namespace

TEST(LayoutFiles, CornerTextParses) {
  const CornerLayout l = parse_cor_txt(kCuboid, 64, 32, "c.txt");
  ASSERT_EQ(l.corners.size(), 4u);
  EXPECT_EQ(l.width, 64);
  EXPECT_EQ(l.corners[3].x, 51.0);
  EXPECT_EQ(l.corners[3].y_ceil, 9.5);
  EXPECT_EQ(l.corners[3].y_floor, 22.5);
  // CRLF line ends, tabs and a trailing blank line are fine.
  EXPECT_EQ(parse_cor_txt("3\t10\r\n3 22\r\n19 9\r\n19 23\r\n35 10\r\n35 22\r\n\r\n", 64, 32).corners.size(), 3u);
  // HoHoNet's +1/2 px shift can put a point just past the edge.
  EXPECT_EQ(parse_cor_txt("64.5 10\n64.5 22\n19 9\n19 23\n35 10\n35 22\n", 64, 32).corners[0].x, 64.5);
  const std::string path = "/tmp/test_layout_files_" + std::to_string(getpid()) + ".txt";
  { std::ofstream(path) << kCuboid; }
  EXPECT_EQ(read_cor_txt(path, 64, 32).corners.size(), 4u);
  unlink(path.c_str());
  EXPECT_NE(error_of([] { read_cor_txt("/no/such/cor.txt", 64, 32); }).find("cannot open corner file /no/such/cor.txt"),
            std::string::npos);
}

TEST(LayoutFiles, BadCornerTextIsRefusedNamingTheLine) {
  EXPECT_COR_FAILS("", "cor_id needs an even number (>= 6) of points");
  EXPECT_COR_FAILS("3 10\n3 22\n19 9\n19 23\n", "cor_id needs an even number (>= 6) of points");
  EXPECT_COR_FAILS("3 10\n3 22\n19 9\n19 23\n35 10\n", "cor_id needs an even number");
  EXPECT_COR_FAILS("3 10\n3 22\nnineteen 9\n", "line 3: expected two numbers 'x y'");
  EXPECT_COR_FAILS("3 10\n3 22 7\n", "line 2: expected two numbers 'x y'");
  EXPECT_COR_FAILS("3\n", "line 1: expected two numbers");
  EXPECT_COR_FAILS("3 10\n3 nan\n", "line 2: expected two numbers");  // iostreams do not read nan
  EXPECT_COR_FAILS("3 10\n3 1e999\n", "line 2: expected two numbers");
  EXPECT_COR_FAILS("3 10\n3 40\n", "line 2: point outside the 64x32 panorama");
  EXPECT_COR_FAILS("-3 10\n", "line 1: point outside the 64x32 panorama");
  EXPECT_COR_FAILS("1e300 10\n", "line 1: point outside");
  EXPECT_COR_FAILS("3 10\n4 22\n19 9\n19 23\n35 10\n35 22\n", "ceiling and floor points of a corner must share x");
  EXPECT_COR_FAILS("3 22\n3 10\n19 9\n19 23\n35 10\n35 22\n",
                   "corner 0: the ceiling point (first of the pair) must be above the floor point");
  std::string many;
  for (int i = 0; i < 4097; ++i) many += "3 10\n3 22\n";
  EXPECT_COR_FAILS(many, "has more than 4096 corners");
  EXPECT_NE(error_of([] { parse_cor_txt(kCuboid, 0, 32, "c.txt"); }, ErrorKind::InvalidArgument).find("is not positive"),
            std::string::npos);
}

TEST(LayoutFiles, BadUvJsonIsRefused) {
  auto uv_error = [](const std::string& text) {
    return error_of([&] { from_uv_json(nlohmann::json::parse(text), 64, 32); });
  };
  EXPECT_NE(uv_error("[1,2]").find("missing \"uv\" array"), std::string::npos);
  EXPECT_NE(uv_error(R"({"uv": 3})").find("missing \"uv\" array"), std::string::npos);
  EXPECT_NE(uv_error(R"({"uv": [[0.1, 0.3], "x"]})").find("\"uv\" entry 1 is not a pair of numbers [u, v]"),
            std::string::npos);
  EXPECT_NE(uv_error(R"({"uv": [[0.1, 0.3, 1]]})").find("entry 0 is not a pair"), std::string::npos);
  EXPECT_NE(uv_error(R"({"uv": [{"u": 0.1}]})").find("entry 0 is not a pair"), std::string::npos);
  // Numbers that are finite but far outside: parsed, then refused by the per-column boundaries.
  const CornerLayout far = from_uv_json(
      nlohmann::json::parse(R"({"uv":[[1e300,0.3],[1e300,0.7],[0.3,0.3],[0.3,0.7],[0.6,0.3],[0.6,0.7]]})"), 64, 32);
  EXPECT_NE(error_of([&] { boundaries_from_corners(far); }, ErrorKind::InvalidArgument)
                .find("a corner is not finite or lies outside the panorama"),
            std::string::npos);
}

TEST(LayoutFiles, DatasetJsonErrorsNameTheFile) {
  const std::string mp =
      R"({"cameraHeight":1.6,"layoutHeight":2.8,"layoutPoints":{"points":[{"xyz":[1,0,1]},{"xyz":[-1,0,1]},)"
      R"({"xyz":[-1,0,-2]},{"xyz":[1,0,-2]}]},"layoutWalls":{"walls":[{"pointsIdx":[0,1]},{"pointsIdx":[1,2]},)"
      R"({"pointsIdx":[2,3]},{"pointsIdx":[3,0]}]}})";
  const DatasetLayout l = parse_matterport_layout(mp, "m.json");
  ASSERT_EQ(l.plan.size(), 4u);
  EXPECT_DOUBLE_EQ(l.ceiling_distance, 1.2);
  EXPECT_EQ(l.plan[2].y(), 2.0);  // z_c = −z
  auto mp_error = [](const std::string& t) { return error_of([&] { parse_matterport_layout(t, "m.json"); }); };
  EXPECT_NE(mp_error("{").find("layout file m.json is not valid JSON"), std::string::npos);
  EXPECT_NE(mp_error("[]").find("MatterportLayout file m.json: "), std::string::npos);
  std::string bad_idx = mp;
  bad_idx.replace(bad_idx.find("[3,0]"), 5, "[9,0]");
  EXPECT_NE(mp_error(bad_idx).find("MatterportLayout file m.json: "), std::string::npos);
  std::string neg_idx = mp;
  neg_idx.replace(neg_idx.find("[3,0]"), 5, "[-1,0]");
  EXPECT_NE(mp_error(neg_idx).find("MatterportLayout file m.json: "), std::string::npos);
  // Past uint64 (JSON reads it as a float): a clear error, not an undefined cast (found by
  // fuzz_layout_text; its input is in tests/fuzz/corpus/layout_text).
  std::string huge_idx = mp;
  huge_idx.replace(huge_idx.find("[2,3]"), 5, "[42222222222222222222,3]");
  EXPECT_NE(mp_error(huge_idx).find("wall point index 4.222222222222222e+19 is not an index of the 4 layout points"),
            std::string::npos)
      << mp_error(huge_idx);
  std::string frac_idx = mp;
  frac_idx.replace(frac_idx.find("[2,3]"), 5, "[1.5,3]");
  EXPECT_NE(mp_error(frac_idx).find("wall point index 1.5 is not an index"), std::string::npos) << mp_error(frac_idx);
  std::string two = mp;
  two.replace(two.find(R"(,{"pointsIdx":[2,3]},{"pointsIdx":[3,0]})"), 40, "");
  EXPECT_NE(mp_error(two).find("fewer than 3 walls"), std::string::npos);
  std::string huge = mp;
  huge.replace(huge.find("[1,0,1]"), 7, "[1e308,0,1e308]");
  EXPECT_EQ(mp_error(huge), "");  // finite
  std::string str = mp;
  str.replace(str.find("1.6"), 3, "\"1.6\"");
  EXPECT_NE(mp_error(str).find("MatterportLayout file m.json: "), std::string::npos);

  const std::string zind =
      R"({"scale_meters_per_coordinate":{"floor_01":2.5},"merger":{"floor_01":{"complete_room_0":{"partial_room_0":)"
      R"({"pano_1":{"camera_height":1.0,"ceiling_height":2.1,"floor_plan_transformation":{"scale":0.6},)"
      R"("layout_visible":{"vertices":[[1,1],[-1,1],[-1,-2],[1,-2]]}}}}}}})";
  const DatasetLayout z = parse_zind_layout(zind, "z.json", "pano_1");
  ASSERT_EQ(z.plan.size(), 4u);
  EXPECT_DOUBLE_EQ(z.camera_height, 1.5);
  auto z_error = [](const std::string& t, const char* pano = "pano_1") {
    return error_of([&] { parse_zind_layout(t, "z.json", pano); });
  };
  EXPECT_NE(z_error(zind, "pano_9").find("ZInD file z.json has no pano_9"), std::string::npos);
  EXPECT_NE(z_error("3").find("ZInD file z.json: "), std::string::npos);
  std::string two_v = zind;
  two_v.replace(two_v.find(",[-1,-2],[1,-2]"), 15, "");
  EXPECT_NE(z_error(two_v).find("ZInD file z.json: fewer than 3 walls"), std::string::npos);
  std::string inf = zind;
  inf.replace(inf.find("\"scale\":0.6"), 11, "\"scale\":1e308");
  EXPECT_NE(z_error(inf).find("is not finite"), std::string::npos);
  EXPECT_NE(error_of([] { read_zind_layout("/no/such/zind.json", "pano_1"); }).find("cannot open layout file"),
            std::string::npos);
}
