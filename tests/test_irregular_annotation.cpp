// docs/spec/GEOMETRY.md §5.2 irregular label (panorama/geometry/irregular_annotation.h) on single pixels
// and a small grid: both signs count, furniture and invalid depth never, a pixel no layout wall
// explains always, absolute and relative thresholds.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "panorama/geometry/irregular_annotation.h"

using namespace pagc;

TEST(IrregularAnnotation, RuleOfGeometry52) {
  using geometry::irregular_pixel;
  geometry::IrregularAnnotationOptions abs;  // τ = 0.05 m
  EXPECT_TRUE(irregular_pixel(true, 3.0, 2.9, abs));     // 10 cm beyond the layout (alcove)
  EXPECT_TRUE(irregular_pixel(true, 2.8, 2.9, abs));     // 10 cm in front (structure)
  EXPECT_FALSE(irregular_pixel(true, 2.94, 2.9, abs));   // within τ
  EXPECT_FALSE(irregular_pixel(false, 1.0, 2.9, abs));   // furniture is never irregular
  EXPECT_FALSE(irregular_pixel(true, 0.0, 2.9, abs));    // invalid depth
  EXPECT_FALSE(irregular_pixel(true, NAN, 2.9, abs));
  EXPECT_TRUE(irregular_pixel(true, 2.0, INFINITY, abs));  // no layout wall explains it
  geometry::IrregularAnnotationOptions rel{0.05, geometry::IrregularThreshold::Relative};
  EXPECT_FALSE(irregular_pixel(true, 10.0, 10.4, rel));  // 4 %
  EXPECT_TRUE(irregular_pixel(true, 10.0, 10.6, rel));   // 6 %
  EXPECT_THROW(geometry::irregular_annotation({1, 0}, {1.0}, {1.0}), Error);
  const auto ir = geometry::irregular_annotation({1, 1, 0}, {1.0, 2.0, 2.0}, {1.0, 1.0, 1.0});
  EXPECT_EQ(ir, (std::vector<uint8_t>{0, 1, 0}));
}
