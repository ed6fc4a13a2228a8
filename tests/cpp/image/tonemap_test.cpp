#include "envmap/image/tonemap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "envmap/core/error.h"

namespace envmap {
namespace {

// The published formulas, restated in double precision.
double aces(double x) { return std::min(1.0, std::max(0.0, x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14))); }
double hable(double x) {
  auto h = [](double v) {
    return (v * (0.15 * v + 0.10 * 0.50) + 0.20 * 0.02) / (v * (0.15 * v + 0.50) + 0.20 * 0.30) - 0.02 / 0.30;
  };
  return std::min(1.0, std::max(0.0, h(2.0 * x) / h(11.2)));
}

TEST(ToneMapTest, CurvesMatchTheirFormulas) {
  for (double c : {0.0, 1e-4, 0.01, 0.18, 0.5, 1.0, 2.0, 7.5, 100.0, 1e6}) {
    const float f = float(c);
    EXPECT_FLOAT_EQ(tone_curve(ToneCurve::Clip, f), float(std::min(c, 1.0))) << c;
    EXPECT_NEAR(tone_curve(ToneCurve::Reinhard, f), c / (1.0 + c), 1e-6) << c;
    EXPECT_NEAR(tone_curve(ToneCurve::Aces, f), aces(c), 1e-6) << c;
    EXPECT_NEAR(tone_curve(ToneCurve::Hable, f), hable(c), 1e-6) << c;
  }
  // Anchors a reader can check by hand: Reinhard maps 1 to 1/2; Hable maps the white point
  // (11.2 after the bias of 2, so 5.6) to 1; ACES saturates near 16 and maps 0.18 to ~0.267.
  EXPECT_FLOAT_EQ(tone_curve(ToneCurve::Reinhard, 1.0f), 0.5f);
  EXPECT_NEAR(tone_curve(ToneCurve::Hable, 5.6f), 1.0f, 1e-6);
  EXPECT_NEAR(tone_curve(ToneCurve::Aces, 0.18f), 0.2666, 1e-3);
}

TEST(ToneMapTest, NegativeNanAndInfinityAreMappedIntoTheUnitInterval) {
  for (ToneCurve curve : {ToneCurve::Clip, ToneCurve::Reinhard, ToneCurve::Aces, ToneCurve::Hable}) {
    EXPECT_EQ(tone_curve(curve, -1.0f), 0.0f);
    EXPECT_EQ(tone_curve(curve, std::numeric_limits<float>::quiet_NaN()), 0.0f);
    EXPECT_EQ(tone_curve(curve, std::numeric_limits<float>::infinity()), 1.0f);
  }
}

TEST(ToneMapTest, ExposureScalesByPowersOfTwoAndLeavesAlphaAlone) {
  Image image(2, 1, 4);
  for (int c = 0; c < 4; ++c) image.at(0, 0, c) = 0.1f * float(c + 1);
  image.at(1, 0, 0) = 3.0f;
  image.at(1, 0, 3) = 0.25f;
  ToneMap tm;
  tm.exposure = 1.0f;  // x 2
  const Image out = tone_mapped(image, tm);
  EXPECT_FLOAT_EQ(out.at(0, 0, 0), 0.2f);
  EXPECT_FLOAT_EQ(out.at(0, 0, 2), 0.6f);
  EXPECT_FLOAT_EQ(out.at(0, 0, 3), 0.4f);  // alpha untouched
  EXPECT_FLOAT_EQ(out.at(1, 0, 0), 1.0f);  // 6 clipped
  EXPECT_FLOAT_EQ(out.at(1, 0, 3), 0.25f);
  tm.exposure = std::numeric_limits<float>::infinity();
  EXPECT_THROW(tone_mapped(image, tm), InvalidArgument);
}

TEST(ToneMapTest, AutoExposurePutsTheNearestRankPercentileAtOne) {
  // 100 grey pixels of luminance 1..100: the 99th nearest-rank percentile is 99.
  Image image(100, 1, 3);
  for (int x = 0; x < 100; ++x) image.set_rgb(x, 0, Color(float(x + 1)));
  EXPECT_NEAR(auto_exposure(image), -std::log2(99.0), 1e-5);
  ToneMap tm;
  tm.auto_exposure = true;
  const Image out = tone_mapped(image, tm);
  EXPECT_NEAR(out.at(98, 0, 0), 1.0f, 1e-5);  // the percentile pixel lands on 1
  EXPECT_LT(out.at(97, 0, 0), 1.0f);
  EXPECT_EQ(auto_exposure(Image(4, 4, 3, 0.0f)), 0.0f);  // black: no exposure change
}

TEST(ToneMapTest, ParseToneMapReadsTheCommandLineFlags) {
  const ToneMap a = parse_tone_map("-1.5", "aces");
  EXPECT_EQ(a.exposure, -1.5f);
  EXPECT_EQ(a.curve, ToneCurve::Aces);
  EXPECT_FALSE(a.auto_exposure);
  EXPECT_TRUE(is_default(parse_tone_map("0", "clip")));
  EXPECT_FALSE(is_default(a));
  const ToneMap b = parse_tone_map("auto", "hable");
  EXPECT_TRUE(b.auto_exposure);
  EXPECT_EQ(b.curve, ToneCurve::Hable);
  for (const char* bad : {"", "1.5x", "nan", "inf", "Auto"}) {
    try {
      parse_tone_map(bad, "clip");
      ADD_FAILURE() << bad;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("--exposure \"" + std::string(bad) + "\": expected"), std::string::npos)
          << e.what();
    }
  }
  try {
    parse_tone_map("0", "filmic");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--tonemap: unknown tone curve \"filmic\"", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"reinhard\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace envmap
