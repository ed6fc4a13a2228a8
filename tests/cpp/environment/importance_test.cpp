// Environment importance sampling: cell probabilities recomputed here from the texels
// (luminance of the 3 x 3 neighbourhood times the exact solid angle), the density integrating
// to 1, chi-square goodness of fit of the sampler against its density, rotated or not, and its
// batched form.
#include "envmap/environment/importance.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "envmap/core/guided_search.h"
#include "envmap/core/rng.h"
#include "envmap/environment/lat_long_map.h"
#include "tests_chi2.h"

namespace envmap {
namespace {

// A small map: dim random texels plus a bright 2 x 1 patch (a "sun").
Image test_map(int w, int h) {
  Image img(w, h, 3);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const SampleKey key{3, std::uint32_t(j * w + i), 0};
      img.set_rgb(i, j, Color(uniform_float(key, 0, 0), uniform_float(key, 0, 1), uniform_float(key, 0, 2)));
    }
  }
  img.set_rgb(5, 3, Color(80.0f, 60.0f, 40.0f));
  img.set_rgb(6, 3, Color(80.0f, 60.0f, 40.0f));
  return img;
}

TEST(EnvironmentSampler, CellProbabilitiesFollowLuminanceTimesSolidAngle) {
  const int w = 24, h = 12;
  const Image img = test_map(w, h);
  const LatLongMap map(img);
  const EnvironmentSampler sampler(map);
  ASSERT_EQ(sampler.width(), w);
  ASSERT_EQ(sampler.height(), h);
  std::vector<double> weight(std::size_t(w) * h);
  double total = 0.0;
  for (int j = 0; j < h; ++j) {
    const double omega = (std::cos(kPiT<double> * j / h) - std::cos(kPiT<double> * (j + 1) / h)) * 2.0 *
                         kPiT<double> / w;
    for (int i = 0; i < w; ++i) {
      double m = 0.0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ii = (i + di + w) % w, jj = std::clamp(j + dj, 0, h - 1);
          m = std::max(m, 0.2126 * img.at(ii, jj, 0) + 0.7152 * img.at(ii, jj, 1) + 0.0722 * img.at(ii, jj, 2));
        }
      }
      weight[std::size_t(j) * w + i] = m * omega;
      total += m * omega;
    }
  }
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      EXPECT_NEAR(sampler.cell_probability(i, j), weight[std::size_t(j) * w + i] / total, 1e-6) << i << " " << j;
    }
  }
}

void expect_fits(const EnvironmentMap& map) {
  const EnvironmentSampler sampler(map);
  EXPECT_NEAR(integrate_sphere([&](const Vec3& d) { return double(sampler.pdf(d)); }, 1024, 1024), 1.0, 2e-3);
  constexpr int n = 300000;
  std::vector<Vec3> samples;
  for (int k = 0; k < n; ++k) {
    const SampleKey key{5, std::uint32_t(k), 0};
    const EnvironmentSampler::Sample s = sampler.sample(uniform_float(key, 0, 4), uniform_float(key, 0, 5));
    EXPECT_NEAR(glm::length(s.direction), 1.0f, 1e-5f);
    if (k % 101 == 0) {
      EXPECT_NEAR(s.pdf / sampler.pdf(s.direction), 1.0f, 1e-3f);
    }
    samples.push_back(s.direction);
  }
  const Chi2Result r = chi2_sphere(samples, n, [&](const Vec3& d) { return double(sampler.pdf(d)); }, 48, 96, 8);
  EXPECT_LT(r.z, kChi2RejectZ) << "chi2 " << r.chi2 << " dof " << r.dof;
}

TEST(EnvironmentSampler, SamplesFitTheDensityByChiSquare) {
  const LatLongMap map(test_map(24, 12));
  expect_fits(map);
  const Mat3 rotation = Mat3(glm::rotate(Mat4(1.0f), 0.7f, glm::normalize(Vec3(1.0f, 2.0f, 0.5f))));
  expect_fits(*map.with_transform(rotation, 2.0f));
}

// sample_many() only requests cache lines before calling sample(): the same bits for random
// numbers, bucket edges of the guided search and their neighbours, 0, the largest float below
// 1, 1 and NaN (outside the guided range), in a batch longer than its chunk.
TEST(EnvironmentSampler, SampleManyIsSampleBitForBit) {
  const LatLongMap map(test_map(300, 150));
  const Mat3 rotation = Mat3(glm::rotate(Mat4(1.0f), 0.4f, Vec3(0.0f, 1.0f, 0.0f)));
  const EnvironmentSampler sampler(*map.with_transform(rotation, 1.0f));
  std::vector<float> u1, u2;
  for (int k = 0; k < 600; ++k) {
    const SampleKey key{9, std::uint32_t(k), 0};
    u1.push_back(uniform_float(key, 0, 0));
    u2.push_back(uniform_float(key, 0, 1));
  }
  const float below_one = std::nextafter(1.0f, 0.0f);
  for (int g = 0; g <= kGuideBuckets; ++g) {
    const float edge = float(g) / float(kGuideBuckets);
    for (float u : {edge, std::nextafter(edge, 0.0f), std::nextafter(edge, 1.0f)}) {
      u1.push_back(std::min(u, below_one));
      u2.push_back(u);
    }
  }
  for (float u : {0.0f, below_one, 1.0f, std::nanf("")}) {
    u1.push_back(0.3f), u2.push_back(u);
    u1.push_back(u), u2.push_back(0.3f);
  }
  std::vector<EnvironmentSampler::Sample> many(u1.size());
  sampler.sample_many(u1.data(), u2.data(), u1.size(), many.data());
  for (std::size_t k = 0; k < u1.size(); ++k) {
    const EnvironmentSampler::Sample one = sampler.sample(u1[k], u2[k]);
    EXPECT_EQ(std::memcmp(&one, &many[k], sizeof(one)), 0) << k << ": u = " << u1[k] << ", " << u2[k];
  }
}

TEST(EnvironmentSampler, BlackMapIsUniformAndTheCacheSharesPerMap) {
  const auto black = std::make_shared<const LatLongMap>(Image(8, 4, 3, 0.0f));
  const auto sampler = environment_sampler(black);
  EXPECT_NEAR(sampler->pdf(Vec3(0.3f, 0.4f, std::sqrt(0.75f))), 1.0f / (4.0f * kPi), 1e-6f);
  EXPECT_EQ(environment_sampler(black), sampler);
  const auto other = std::make_shared<const LatLongMap>(Image(8, 4, 3, 0.0f));
  EXPECT_NE(environment_sampler(other), sampler);
}

}  // namespace
}  // namespace envmap
