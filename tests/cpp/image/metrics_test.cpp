// metrics: per-pixel error, its three-tier summary and PSNR, on images small enough to
// work out by hand.
#include "envmap/image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "envmap/core/error.h"

namespace envmap {
namespace {

TEST(Metrics, PixelErrorIsMeanAbsoluteRgbDifference) {
  Image a(2, 1, 4), b(2, 1, 4);
  a.set_rgb(0, 0, Color(1.0f, 0.5f, 0.0f));
  b.set_rgb(0, 0, Color(0.4f, 0.5f, 0.3f));  // |0.6| + 0 + |0.3| over 3 = 0.3
  a.at(1, 0, 3) = 9.0f;                      // the fourth channel is ignored
  const Image e = pixel_error(a, b);
  ASSERT_EQ(e.channels(), 1);
  EXPECT_NEAR(e.at(0, 0, 0), 0.3f, 1e-7);
  EXPECT_EQ(e.at(1, 0, 0), 0.0f);
  Image g1(1, 1, 1, 0.25f), g2(1, 1, 1, 1.0f);
  EXPECT_NEAR(pixel_error(g1, g2).at(0, 0, 0), 0.75f, 1e-7);
}

TEST(Metrics, NanNeverPasses) {
  Image a(1, 1, 3), b(1, 1, 3);
  a.at(0, 0, 1) = std::numeric_limits<float>::quiet_NaN();
  const ErrorStats s = compare_images(a, b, {0.1, 1.0, 1e30});
  EXPECT_TRUE(std::isinf(s.max));
  EXPECT_EQ(s.fraction_above, 1.0);
  EXPECT_FALSE(s.passes({0.1, 1.0, 1e30}));
  EXPECT_EQ(psnr(a, b), -std::numeric_limits<double>::infinity());
}

TEST(Metrics, ThreeTiers) {
  // Ten pixels with errors 0, 0.125, ..., 1.125 (exact in float): 5 of them exceed 0.6.
  Image a(10, 1, 1), b(10, 1, 1);
  for (int x = 0; x < 10; ++x) b.at(x, 0, 0) = 0.125f * x;
  const ErrorStats s = compare_images(a, b, {0.6, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(s.mean, 0.5625);
  EXPECT_DOUBLE_EQ(s.max, 1.125);
  EXPECT_EQ(s.max_x, 9);
  EXPECT_DOUBLE_EQ(s.fraction_above, 0.5);
  EXPECT_TRUE(s.passes({0.6, 0.5, 1.125}));
  EXPECT_FALSE(s.passes({0.6, 0.49, 1.125}));  // too many over the threshold
  EXPECT_FALSE(s.passes({0.6, 0.5, 1.1}));     // one pixel over the hard limit
  EXPECT_THROW(s.passes({0.5, 0.5, 1.125}), InvalidArgument);
  EXPECT_NE(s.describe().find("50% of pixels above 0.6"), std::string::npos) << s.describe();
}

TEST(Metrics, PsnrMatchesClosedForm) {
  // Every value off by 0.1: MSE = 0.01, PSNR = 10 log10(1 / 0.01) = 20 dB.
  Image a(3, 2, 3, 0.5f), b(3, 2, 3, 0.6f);
  EXPECT_NEAR(psnr(a, b), 20.0, 1e-5);
  EXPECT_NEAR(psnr(a, b, 2.0), 20.0 + 20.0 * std::log10(2.0), 1e-5);
  EXPECT_EQ(psnr(a, a), std::numeric_limits<double>::infinity());
}

TEST(Metrics, ShapeMismatchNamesBothShapes) {
  try {
    pixel_error(Image(3, 2, 3), Image(2, 3, 3));
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("2x3x3 vs 3x2x3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(error_stats(Image(2, 2, 3), 0.1), InvalidArgument);
}

}  // namespace
}  // namespace envmap
