// Mip pyramids, box filters, trilinear level selection and the fast atan2 of the samplers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "envmap/core/parallel.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/sampling.h"

namespace envmap {
namespace {

Image random_image(int w, int h, int c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image image(w, h, c);
  for (std::size_t k = 0; k < image.size(); ++k) image.data()[k] = u(rng);
  return image;
}

TEST(EnvSampling, MipLevelSizesHalveDownToOneTexel) {
  EXPECT_EQ(mip_level_count(1, 1), 1);
  EXPECT_EQ(mip_level_count(2048, 1024), 12);
  EXPECT_EQ(mip_level_count(7, 3), 3);  // 7x3, 3x1, 1x1
  const std::vector<Image> chain = build_mip_chain(random_image(7, 3, 2, 1));
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(chain[0].width(), 3);
  EXPECT_EQ(chain[0].height(), 1);
  EXPECT_EQ(chain[1].width(), 1);
  EXPECT_EQ(chain[1].height(), 1);
}

TEST(EnvSampling, EvenLevelsAreTwoByTwoBoxAverages) {
  const Image src = random_image(8, 6, 3, 2);
  const Image dst = box_downsample(src, 4, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) {
        const float mean = 0.25f * (src.at(2 * x, 2 * y, c) + src.at(2 * x + 1, 2 * y, c) +
                                    src.at(2 * x, 2 * y + 1, c) + src.at(2 * x + 1, 2 * y + 1, c));
        EXPECT_NEAR(dst.at(x, y, c), mean, 1e-6f) << x << "," << y;
      }
}

TEST(EnvSampling, OddSizesAverageExactAreas) {
  // 3 -> 1 averages all three texels; 5 -> 2 covers [0, 2.5) and [2.5, 5): weights 1, 1, 0.5 over 2.5.
  Image src(5, 1, 1);
  for (int x = 0; x < 5; ++x) src.at(x, 0, 0) = float(x * x);
  const Image two = box_downsample(src, 2, 1);
  EXPECT_NEAR(two.at(0, 0, 0), (0.0f + 1.0f + 0.5f * 4.0f) / 2.5f, 1e-6f);
  EXPECT_NEAR(two.at(1, 0, 0), (0.5f * 4.0f + 9.0f + 16.0f) / 2.5f, 1e-6f);
  // The whole-image mean survives every level (area weights sum to one).
  const Image img = random_image(13, 7, 1, 3);
  double mean = 0.0;
  for (std::size_t k = 0; k < img.size(); ++k) mean += img.data()[k];
  mean /= double(img.size());
  const std::vector<Image> chain = build_mip_chain(img);
  EXPECT_NEAR(chain.back().at(0, 0, 0), mean, 1e-5);
}

TEST(EnvSampling, ConstantMapIsConstantAtEveryLevelAndFilter) {
  const LatLongMap map(Image(64, 32, 3, 0.75f));
  std::mt19937 rng(4);
  std::normal_distribution<float> g;
  for (int k = 0; k < 500; ++k) {
    const Vec3 d(g(rng), g(rng), g(rng));
    for (float lod = 0.0f; lod <= 7.0f; lod += 0.37f) {
      for (Filter f : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area}) {
        const Color c = map.sample_lod(d, f, lod);
        ASSERT_NEAR(c.r, 0.75f, 1e-6f);
        ASSERT_NEAR(c.b, 0.75f, 1e-6f);
      }
    }
  }
}

TEST(EnvSampling, TrilinearBlendsTheTwoLevelsAroundLod) {
  // Columns alternate 0 / 1: level 0 is the pattern, level 1 is 0.5 everywhere.
  Image img(16, 8, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) img.at(x, y, 0) = float(x % 2);
  const LatLongMap map(std::move(img));
  // Direction of texel (5, 3)'s centre: level 0 reads exactly 1 there.
  const Vec3 d = latlong_dir(Vec2(5.5f / 16.0f, 3.5f / 8.0f));
  EXPECT_NEAR(map.sample_lod(d, Filter::Bilinear, 0.0f).r, 1.0f, 1e-4f);
  for (float lod : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
    const float expected = (1.0f - lod) * 1.0f + lod * 0.5f;
    EXPECT_NEAR(map.sample_lod(d, Filter::Trilinear, lod).r, expected, 1e-4f) << "lod " << lod;
  }
}

TEST(EnvSampling, LodFromConeIsLog2OfConeOverTexelAngle) {
  const LatLongMap map(Image(256, 128, 1, 1.0f));  // texel angle 2 pi / 256, 9 levels
  const float a = 2.0f * kPi / 256.0f;
  EXPECT_FLOAT_EQ(map.texel_angle(), a);
  EXPECT_FLOAT_EQ(lod_from_cone(0.0f, a, 9), 0.0f);
  EXPECT_FLOAT_EQ(lod_from_cone(a, a, 9), 0.0f);
  EXPECT_NEAR(lod_from_cone(4.0f * a, a, 9), 2.0f, 1e-6f);
  EXPECT_NEAR(lod_from_cone(std::sqrt(8.0f) * a, a, 9), 1.5f, 1e-6f);
  EXPECT_FLOAT_EQ(lod_from_cone(1e6f, a, 9), 8.0f);  // clamped to the last level
  EXPECT_FLOAT_EQ(lod_from_cone(std::nanf(""), a, 9), 0.0f);
  // sample(cone) == sample_lod(log2(cone / a)) on a map whose levels differ.
  Image img(256, 128, 1);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) img.at(x, y, 0) = float((x / 3 + y / 5) % 2);
  const LatLongMap varied(std::move(img));
  const Vec3 d(0.3f, 0.2f, 0.9f);
  for (float lod : {0.5f, 1.0f, 2.25f, 3.7f})
    EXPECT_NEAR(varied.sample(d, Filter::Trilinear, varied.texel_angle_at(d) * std::exp2(lod)).r,
                varied.sample_lod(d, Filter::Trilinear, lod).r, 1e-5f);
  // 2 pi / W at every latitude.
  EXPECT_FLOAT_EQ(varied.texel_angle_at(glm::normalize(Vec3(0.1f, 1.0f, 0.0f))), a);
}

TEST(EnvSampling, FastAtan2MatchesLibmBelowFloatResolution) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const float y = float(g(rng)), x = float(g(rng));
    worst = std::max(worst, std::abs(double(fast_atan2(y, x)) - std::atan2(double(y), double(x))));
  }
  EXPECT_LT(worst, 4e-7) << "max |fast_atan2 - atan2| = " << worst;  // float ulp of pi is 2.4e-7
  EXPECT_EQ(fast_atan2(-0.0f, -1.0f), std::atan2(-0.0f, -1.0f));
  EXPECT_EQ(fast_atan2(0.0f, -1.0f), std::atan2(0.0f, -1.0f));
  EXPECT_EQ(fast_atan2(1.0f, 0.0f), std::atan2(1.0f, 0.0f));
}

TEST(EnvSampling, InvalidDirectionsReadZeroNotGarbage) {
  const LatLongMap map(Image(8, 4, 3, 1.0f));
  for (const Vec3& d : {Vec3(0.0f), Vec3(std::nanf(""), 0.0f, 1.0f), Vec3(INFINITY, 0.0f, 0.0f)}) {
    EXPECT_EQ(map.sample(d, Filter::Bilinear), Color(0.0f));
  }
}

TEST(EnvSampling, ConcurrentFirstTrilinearReadsBuildMipsOnceAndAgree) {
  // Many threads hit fresh maps' lazy pyramids at once; every read must equal the one made
  // afterwards on a single thread (the build is once-only and complete before any read).
  const Image img = random_image(256, 128, 3, 9);
  FloatBuffer faces(6 * 64 * 64 * 3);
  std::copy(img.data(), img.data() + faces.size(), faces.data());
  const LatLongMap latlong{Image(img)};
  const CubeMap cube(64, 3, faces);
  const std::size_t n = 20000;
  std::vector<Color> parallel(2 * n);
  auto dir = [](std::size_t k) {
    const float a = 0.61803f * float(k), b = 0.1f + 0.0001f * float(k);
    return Vec3(std::cos(a) * std::sin(b * 7), std::cos(b * 7), std::sin(a) * std::sin(b * 7));
  };
  parallel_for(n, 64, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      parallel[k] = latlong.sample_lod(dir(k), Filter::Trilinear, 0.5f + float(k % 7));
      parallel[n + k] = cube.sample_lod(dir(k), Filter::Trilinear, 0.5f + float(k % 6));
    }
  });
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(parallel[k], latlong.sample_lod(dir(k), Filter::Trilinear, 0.5f + float(k % 7))) << k;
    ASSERT_EQ(parallel[n + k], cube.sample_lod(dir(k), Filter::Trilinear, 0.5f + float(k % 6))) << k;
  }
}

}  // namespace
}  // namespace envmap
