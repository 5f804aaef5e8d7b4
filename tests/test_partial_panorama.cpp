// Partial panoramas (panorama/resample/partial_panorama.h) and the mapping of a model-size Result
// to the photo's pixels (api/result_resample.h), host only (no GPU):
//   - band planning: rows, symmetry about the horizon, the errors (DEG out of range, taller than
//     2:1, odd width, DEG disagreeing with the aspect);
//   - placement round trip: the image's rows come back exactly from the canvas; the padding
//     replicates the band's edge rows; band_to_canvas inverts the placement; band_grid maps an
//     image row to the model row at its latitude;
//   - a synthetic model-size Result upsampled to a 2:1 photo and to a band: sizes, the fusion
//     identity D_f = w·D_b + (1 − w)·D_p at every output pixel, valid stays 0/1, the layout's
//     columns and corners rescaled; invalidate_outside_band clears exactly the padded rows.
// pagc-sanitize: host band placement
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "base/error.h"
#include "api/result_resample.h"
#include "panorama/geometry/conventions.h"
#include "panorama/resample/partial_panorama.h"

using namespace pagc;
using namespace pagc::resample;

namespace {

RgbImage gradient_image(int w, int h) {
  RgbImage im;
  im.width = w;
  im.height = h;
  im.rgb.resize(size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &im.rgb[(size_t(y) * w + x) * 3];
      p[0] = static_cast<uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<uint8_t>(y * 255 / std::max(1, h - 1));
      p[2] = static_cast<uint8_t>((x * 7 + y * 13) % 256);
    }
  return im;
}

}  // namespace

TEST(PanoramaBand, PlanIsSymmetricAndMatchesTheAspect) {
  // 2048×600 at 360° across covers 105.47° at square pixels; canvas 2048×1024.
  const PanoramaBand b = plan_panorama_band(2048, 600, 360.0 * 600 / 2048);
  EXPECT_EQ(b.canvas_width, 2048);
  EXPECT_EQ(b.canvas_height, 1024);
  EXPECT_EQ(b.rows, 600);
  EXPECT_EQ(b.top, (1024 - 600) / 2);
  EXPECT_FALSE(b.rows_resampled());
  EXPECT_NEAR(b.band_vfov_deg(), 360.0 * 600 / 2048, 1e-12);
  // A rounded DEG (105) still gives 598 rows: within 5 %, resampled.
  const PanoramaBand r = plan_panorama_band(2048, 600, 105.0);
  EXPECT_EQ(r.rows, 598);
  EXPECT_TRUE(r.rows_resampled());
  // The canvas rows inside are exactly top .. top+rows−1.
  const std::vector<uint8_t> v = band_row_valid(b, 1024);
  for (int y = 0; y < 1024; ++y) EXPECT_EQ(v[y], (y >= b.top && y < b.top + b.rows) ? 1 : 0) << y;
  // On the model's 128 rows: those with |φ| < 52.734°. Here the band's edge falls exactly on the
  // centres of rows 26 and 101 (600/1024 of 128 rows is 75, odd); such a row is out on both sides,
  // so 74 rows, symmetric about the horizon.
  const std::vector<uint8_t> m = band_row_valid(b, 128);
  int n = 0;
  for (int y = 0; y < 128; ++y) {
    n += m[y];
    EXPECT_EQ(m[y], m[127 - y]) << "not symmetric about the horizon at row " << y;
  }
  EXPECT_EQ(n, 74);
  EXPECT_EQ(m[26], 0);
  EXPECT_EQ(m[27], 1);
}

TEST(PanoramaBand, BadValuesAreClearErrors) {
  const auto message = [](int w, int h, double deg) {
    try {
      plan_panorama_band(w, h, deg);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(2048, 600, 0.0).find("outside (0, 180)"), std::string::npos);
  EXPECT_NE(message(2048, 600, 180.0).find("outside (0, 180)"), std::string::npos);
  EXPECT_NE(message(2048, 600, -10.0).find("outside (0, 180)"), std::string::npos);
  EXPECT_NE(message(2048, 600, NAN).find("outside (0, 180)"), std::string::npos);
  EXPECT_NE(message(1000, 600, 100.0).find("taller than 2:1"), std::string::npos);  // would be 216°
  EXPECT_NE(message(2047, 600, 100.0).find("odd"), std::string::npos);
  EXPECT_NE(message(2048, 600, 60.0).find("does not match"), std::string::npos);    // 341 rows, not 600
  EXPECT_NE(message(2048, 600, 120.0).find("does not match"), std::string::npos);   // 682 rows
}

TEST(PanoramaBand, PlacementRoundTrip) {
  const RgbImage image = gradient_image(512, 150);
  const PanoramaBand b = plan_panorama_band(512, 150, 360.0 * 150 / 512);
  ASSERT_EQ(b.rows, 150);
  ASSERT_EQ(b.top, 53);
  const RgbImage canvas = place_on_canvas(image, b);
  ASSERT_EQ(canvas.width, 512);
  ASSERT_EQ(canvas.height, 256);
  // The band is the image, byte for byte; the padding repeats the band's first / last row.
  for (int y = 0; y < 256; ++y) {
    const int src = std::clamp(y - b.top, 0, 149);
    for (int x = 0; x < 512; ++x)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(canvas.rgb[(size_t(y) * 512 + x) * 3 + c], image.rgb[(size_t(src) * 512 + x) * 3 + c])
            << y << "," << x;
  }
  // band_to_canvas inverts the placement: band row values land on their canvas rows, padding NaN.
  std::vector<float> values(512 * 150);
  for (size_t i = 0; i < values.size(); ++i) values[i] = float(i);
  const std::vector<float> on_canvas = band_to_canvas(values, b, NAN);
  for (int y = 0; y < 256; ++y) {
    const bool inside = y >= b.top && y < b.top + 150;
    for (int x = 0; x < 512; x += 97) {
      const float v = on_canvas[size_t(y) * 512 + x];
      if (inside) ASSERT_EQ(v, values[size_t(y - b.top) * 512 + x]);
      else ASSERT_TRUE(std::isnan(v));
    }
  }
  // band_grid: image row Y sits at canvas row top + Y, i.e. at the model (128-row) row with the
  // same latitude (exact in double: 1e-12 rad).
  const SampleGrid g = band_grid(b, 256, 128);
  for (int y : {0, 1, 74, 75, 149})
    EXPECT_NEAR(geometry::latitude(g.src_y[y], 128), geometry::latitude(b.top + y, 256), 1e-12) << y;
  EXPECT_NEAR(geometry::longitude(g.src_x[0], 256), geometry::longitude(0, 512), 1e-12);
  // A wrong-size image is refused.
  EXPECT_THROW(place_on_canvas(gradient_image(512, 149), b), Error);
}

TEST(PanoramaBand, ResampledRowsRoundTripToTheirRows) {
  // 512×150 stated as 104°: 148 canvas rows; the image is resampled to them and band_to_canvas
  // maps each canvas row to the nearest image row at its position, monotonically, covering 0..149.
  const PanoramaBand b = plan_panorama_band(512, 150, 104.0);
  ASSERT_EQ(b.rows, 148);
  std::vector<float> values(512 * 150);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 512; ++x) values[size_t(y) * 512 + x] = float(y);
  const std::vector<float> c = band_to_canvas(values, b, -1.0f);
  float prev = -1;
  for (int y = b.top; y < b.top + b.rows; ++y) {
    const float row = c[size_t(y) * 512];
    EXPECT_GE(row, prev);
    EXPECT_NEAR(row, (y - b.top + 0.5) * 150.0 / 148.0 - 0.5, 0.5 + 1e-9);  // nearest row
    prev = row;
  }
  EXPECT_EQ(c[size_t(b.top) * 512], 0.0f);
  EXPECT_EQ(c[size_t(b.top + b.rows - 1) * 512], 149.0f);
}

namespace {

// A model-size Result (64×32) with every map filled smoothly and a layout.
Result fake_result(int w, int h) {
  Result r;
  r.width = w;
  r.height = h;
  const size_t n = size_t(w) * h;
  r.predicted_depth.resize(n);
  r.background_depth.resize(n);
  r.fusion_weight.resize(n);
  r.background_valid.resize(n);
  r.background_prob.resize(n);
  r.irregular_prob.resize(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      r.predicted_depth[i] = 2.0f + 0.5f * std::sin(0.2f * x) + 0.01f * y;
      r.background_depth[i] = 2.2f + 0.3f * std::cos(0.1f * x);
      r.fusion_weight[i] = 0.5f + 0.4f * std::sin(0.3f * x + 0.2f * y);
      r.background_valid[i] = (x / 8) % 2 ? 1.0f : 0.0f;
      r.background_prob[i] = 0.3f;
      r.irregular_prob[i] = 0.1f;
    }
  r.fused_depth.resize(n);
  for (size_t i = 0; i < n; ++i)
    r.fused_depth[i] = r.fusion_weight[i] * r.background_depth[i] + (1 - r.fusion_weight[i]) * r.predicted_depth[i];
  LayoutResult l;
  l.corner_logit.assign(w, 0.0f);
  l.phi_ceil.assign(w, -0.6f);
  l.phi_floor.assign(w, 0.7f);
  l.decoded.corners.width = w;
  l.decoded.corners.height = h;
  l.decoded.corners.corners = {{10.0, 8.0, 24.0}, {30.0, 9.0, 23.0}};
  l.decoded.peaks = {10, 30};
  r.layout = l;
  r.camera_height = 1.5;
  return r;
}

void expect_fusion_identity(const Result& o) {
  ASSERT_EQ(o.fused_depth.size(), size_t(o.width) * o.height);
  for (size_t i = 0; i < o.fused_depth.size(); ++i) {
    const float w = o.fusion_weight[i];
    const float expected = w * o.background_depth[i] + (1 - w) * o.predicted_depth[i];
    // Recomposed from the upsampled maps with this very expression: float rounding only (1e-6 m).
    ASSERT_NEAR(o.fused_depth[i], expected, 1e-6f) << i;
    ASSERT_TRUE(o.background_valid[i] == 0.0f || o.background_valid[i] == 1.0f);
  }
}

}  // namespace

TEST(ResultResample, UpsampleToPhotoKeepsTheFusionIdentityAndRescalesTheLayout) {
  const Result r = fake_result(64, 32);
  const RgbImage photo = gradient_image(256, 128);
  const Result o = upsample_result(r, photo);
  EXPECT_EQ(o.width, 256);
  EXPECT_EQ(o.height, 128);
  EXPECT_EQ(o.camera_height, 1.5);
  expect_fusion_identity(o);
  ASSERT_TRUE(o.layout);
  EXPECT_EQ(o.layout->phi_ceil.size(), 256u);
  EXPECT_NEAR(o.layout->phi_ceil[100], -0.6f, 1e-6f);  // constant columns stay constant
  EXPECT_EQ(o.layout->decoded.corners.width, 256);
  EXPECT_EQ(o.layout->decoded.corners.height, 128);
  // Pixel centre onto pixel centre: x' = (x + ½)·4 − ½ (exact in double).
  EXPECT_DOUBLE_EQ(o.layout->decoded.corners.corners[0].x, 41.5);
  EXPECT_DOUBLE_EQ(o.layout->decoded.corners.corners[0].y_ceil, 33.5);
  EXPECT_EQ(o.layout->decoded.peaks[0], 42);  // lround(41.5)
  // Depth stays within its source range (edge-aware is a weighted mean of the 4 neighbours).
  for (float d : o.predicted_depth) ASSERT_TRUE(d > 1.49f && d < 2.82f) << d;
  EXPECT_THROW(upsample_result(Result{}, photo), Error);
}

TEST(ResultResample, BandResultHasNoPaddingAndModelResultMarksIt) {
  const Result r = fake_result(64, 32);
  const RgbImage image = gradient_image(256, 64);  // 90° band of a 256-wide panorama
  const PanoramaBand b = plan_panorama_band(256, 64, 90.0);
  ASSERT_EQ(b.rows, 64);
  const Result o = upsample_result_to_band(r, image, b);
  EXPECT_EQ(o.width, 256);
  EXPECT_EQ(o.height, 64);
  expect_fusion_identity(o);
  for (float d : o.fused_depth) ASSERT_TRUE(std::isfinite(d) && d > 0);  // all inside the band
  ASSERT_TRUE(o.layout);
  EXPECT_EQ(o.layout->decoded.corners.height, 128);  // the layout refers to the whole canvas
  // At the model's size, the padded rows are cleared in every map, the band's rows untouched.
  Result m = r;
  invalidate_outside_band(m, b);
  const std::vector<uint8_t> rows = band_row_valid(b, 32);
  int cleared = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const size_t i = size_t(y) * 64 + x;
      if (rows[y]) {
        ASSERT_EQ(m.fused_depth[i], r.fused_depth[i]);
        continue;
      }
      ++cleared;
      ASSERT_TRUE(std::isnan(m.fused_depth[i]) && std::isnan(m.predicted_depth[i]) && std::isnan(m.background_depth[i]));
      ASSERT_EQ(m.fusion_weight[i], 0.0f);
      ASSERT_EQ(m.background_valid[i], 0.0f);
      ASSERT_EQ(m.background_prob[i], 0.0f);
      ASSERT_EQ(m.irregular_prob[i], 0.0f);
    }
  EXPECT_EQ(cleared, 16 * 64);  // 90° of 180°: half the rows
}
