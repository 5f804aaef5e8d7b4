// Room numbers (panorama/geometry/room_measurements.h) on the analytic rooms of docs/spec/GEOMETRY.md §4.1,
// exactly from their polygons and, for the box, after the whole layout chain (boundaries →
// corner logits → Manhattan decoding → metric plan). Host only.
// pagc-sanitize: host geometry
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "panorama/geometry/analytic_scenes.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/geometry/room_measurements.h"

using namespace pagc;
using namespace pagc::geometry;

TEST(RoomMeasurements, BoxFromItsPolygonIsExact) {
  const AnalyticRoom box = box_room();  // 4 m × 5 m × 2.8 m, h_c 1.5, h_u 1.3
  const RoomMeasurements m = measure_room(box.plan, box.h_c, box.h_u);
  EXPECT_NEAR(m.camera_height, 1.5, 1e-15);
  EXPECT_NEAR(m.ceiling_distance, 1.3, 1e-15);
  EXPECT_NEAR(m.ceiling_height, 2.8, 1e-12);
  EXPECT_NEAR(m.floor_area, 20.0, 1e-12);
  EXPECT_NEAR(m.perimeter, 18.0, 1e-12);
  ASSERT_EQ(m.wall_lengths.size(), 4u);
  const double want[] = {4.0, 5.0, 4.0, 5.0};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m.wall_lengths[k], want[k], 1e-12) << k;
  // Floor at y = +h_c (y down), ceiling at y = −h_u, (x, z) the polygon's vertex.
  ASSERT_EQ(m.floor_corners.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m.floor_corners[k], Eigen::Vector3d(box.plan[k].x(), 1.5, box.plan[k].y())) << k;
    EXPECT_EQ(m.ceiling_corners[k], Eigen::Vector3d(box.plan[k].x(), -1.3, box.plan[k].y())) << k;
  }
}

TEST(RoomMeasurements, LShapedRoomAreaIsNotItsHull) {
  const AnalyticRoom l = l_room();  // [0,6]×[0,3] ∪ [0,3]×[0,6]: area 27, not the hull's 31.5
  const RoomMeasurements m = measure_room(l.plan, l.h_c, l.h_u);
  EXPECT_NEAR(m.floor_area, 27.0, 1e-12);
  EXPECT_NEAR(m.perimeter, 24.0, 1e-12);
  const double want[] = {6.0, 3.0, 3.0, 3.0, 3.0, 6.0};
  ASSERT_EQ(m.wall_lengths.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(m.wall_lengths[k], want[k], 1e-12) << k;
  EXPECT_NEAR(m.ceiling_height, 2.7, 1e-12);
  // Either orientation gives the same area.
  FloorPlan reversed(l.plan.rbegin(), l.plan.rend());
  EXPECT_NEAR(measure_room(reversed, l.h_c, l.h_u).floor_area, 27.0, 1e-12);
}

TEST(RoomMeasurements, BoxThroughTheLayoutDecoderWithinAMillimetre) {
  // Exact boundaries of the box at 1024×512 and HorizonNet-style corner logits (0.96^distance),
  // decoded as in manhattan mode; the decoded corners are within 0.01 px (docs/spec/GEOMETRY.md T6), so
  // lengths within 1 mm and the area within 5e-3 m² (≈ perimeter × 1 mm / 4 … generous).
  const int W = 1024, H = 512;
  const AnalyticRoom box = box_room();
  const ColumnBoundaries cb = render_boundaries(box.plan, box.h_c, box.h_u, W);
  const CornerLayout gt = corners_from_floor_plan(box.plan, box.h_c, box.h_u, W, H);
  std::vector<double> z(W);
  for (int x = 0; x < W; ++x) {
    double d = 1e9;
    for (const auto& k : gt.corners) d = std::min({d, std::abs(x - k.x), W - std::abs(x - k.x)});
    const double p = std::min(std::pow(0.96, d), 1.0 - 1e-6);
    z[x] = std::log(p / (1.0 - p));
  }
  const LayoutDecodeResult dec = decode_manhattan_layout(z.data(), cb.phi_ceil.data(), cb.phi_floor.data(), W, H);
  ASSERT_TRUE(dec.valid) << dec.note;
  const RoomMeasurements m = measure_room(dec.metric_plan(box.h_c), box.h_c, dec.ratio.kappa * box.h_c);
  EXPECT_NEAR(m.ceiling_height, 2.8, 1e-3);
  EXPECT_NEAR(m.floor_area, 20.0, 5e-3);
  EXPECT_NEAR(m.perimeter, 18.0, 4e-3);
  ASSERT_EQ(m.wall_lengths.size(), 4u);
  std::vector<double> lengths = m.wall_lengths;
  std::sort(lengths.begin(), lengths.end());
  const double want[] = {4.0, 4.0, 5.0, 5.0};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(lengths[k], want[k], 1e-3) << k;
  // Every decoded floor corner is within 1 mm of one of the box's corners, on the floor plane.
  for (const auto& c : m.floor_corners) {
    double best = 1e9;
    for (const auto& v : box.plan) best = std::min(best, std::hypot(c.x() - v.x(), c.z() - v.y()));
    EXPECT_LT(best, 1e-3) << c.transpose();
    EXPECT_DOUBLE_EQ(c.y(), 1.5);
  }
}

TEST(RoomMeasurements, BadInputsThrowOneLine) {
  const AnalyticRoom box = box_room();
  const auto expect_invalid = [](auto f, const char* needle) {
    try {
      f();
      ADD_FAILURE() << "no Error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_invalid([&] { measure_room({{0, 1}, {1, 1}}, 1.5, 1.3); }, "2 corners");
  expect_invalid([&] { measure_room({{0, 1}, {1, 1}, {NAN, 2}}, 1.5, 1.3); }, "not finite");
  expect_invalid([&] { measure_room(box.plan, NAN, 1.3); }, "finite and > 0");
  expect_invalid([&] { measure_room(box.plan, 1.5, 0.0); }, "finite and > 0");
}
