// panorama/result_layout.h: Result's plain DecodedLayout and the geometry library's
// LayoutDecodeResult carry the same values, so a round trip through the public form is exact
// (what output_files, eval and the soak test rely on when they score or write a Result's layout).
#include <gtest/gtest.h>

#include "panorama/result_layout.h"

namespace pagc {
namespace {

geometry::LayoutDecodeResult example() {
  geometry::LayoutDecodeResult d;
  d.valid = true;
  d.cuboid = true;
  d.note = "general polygon invalid: fell back to cuboid";
  d.ratio.z0 = 50.0;
  d.ratio.z1 = -31.25;
  d.ratio.kappa = 1.6;
  d.peaks = {3, 40, 77, 101};
  d.walls = {{0, 12.5, 0.9, 0}, {1, -7.25, 0.4, -1}};
  d.yaw = 0.123456789;
  d.corners.width = 256;
  d.corners.height = 128;
  d.corners.corners = {{3.25, 40.5, 90.125}, {40.0, 38.0, 92.0}, {77.5, 41.0, 88.75}};
  d.plan_pp = {{1.0, -2.0}, {3.5, 4.25}, {-0.125, 7.0}};
  d.plan_unit = {{0.1, 0.2}, {-0.3, 0.4}, {0.5, -0.6}};
  return d;
}

TEST(LayoutConversion, RoundTripThroughThePublicFormIsExact) {
  const geometry::LayoutDecodeResult d = example();
  const DecodedLayout pub = to_public(d);
  EXPECT_EQ(pub.corners.corners.size(), 3u);
  EXPECT_EQ(pub.plan_unit[2][1], -0.6);
  EXPECT_EQ(pub.walls[1].group, -1);

  const geometry::LayoutDecodeResult back = to_geometry(pub);
  EXPECT_EQ(back.valid, d.valid);
  EXPECT_EQ(back.cuboid, d.cuboid);
  EXPECT_EQ(back.note, d.note);
  EXPECT_EQ(back.ratio.z0, d.ratio.z0);
  EXPECT_EQ(back.ratio.z1, d.ratio.z1);
  EXPECT_EQ(back.ratio.kappa, d.ratio.kappa);
  EXPECT_EQ(back.peaks, d.peaks);
  ASSERT_EQ(back.walls.size(), d.walls.size());
  for (size_t i = 0; i < d.walls.size(); ++i) {
    EXPECT_EQ(back.walls[i].type, d.walls[i].type);
    EXPECT_EQ(back.walls[i].value, d.walls[i].value);
    EXPECT_EQ(back.walls[i].score, d.walls[i].score);
    EXPECT_EQ(back.walls[i].group, d.walls[i].group);
  }
  EXPECT_EQ(back.yaw, d.yaw);
  EXPECT_EQ(back.corners.width, d.corners.width);
  EXPECT_EQ(back.corners.height, d.corners.height);
  ASSERT_EQ(back.corners.corners.size(), d.corners.corners.size());
  for (size_t i = 0; i < d.corners.corners.size(); ++i) {
    EXPECT_EQ(back.corners.corners[i].x, d.corners.corners[i].x);
    EXPECT_EQ(back.corners.corners[i].y_ceil, d.corners.corners[i].y_ceil);
    EXPECT_EQ(back.corners.corners[i].y_floor, d.corners.corners[i].y_floor);
  }
  EXPECT_EQ(back.plan_pp, d.plan_pp);
  EXPECT_EQ(back.plan_unit, d.plan_unit);
  // What the library derives from it is unchanged too.
  EXPECT_EQ(back.uv_json().dump(), d.uv_json().dump());
  EXPECT_EQ(back.metric_plan(1.5), d.metric_plan(1.5));
}

}  // namespace
}  // namespace pagc
