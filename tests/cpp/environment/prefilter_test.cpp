// GGX prefiltering (prefilter.h): the alpha-per-level mapping, a linear environment against its
// closed-form convolution (a 1D integral), constants, level 0, thread counts, bad options and
// cancellation. tests/python/test_prefilter.py compares against brute-force numpy convolutions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/progress.h"
#include "envmap/core/transform.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/flat_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/prefilter.h"
#include "envmap/image/image.h"

namespace envmap {
namespace {

const DVec3 kAxis = glm::normalize(DVec3(0.3, 0.5, 0.81));

// A one-channel cube whose texels hold 2 + d.kAxis at their centre direction d.
CubeMap linear_cube(int n) {
  FloatBuffer data;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        data.push_back(float(2.0 + glm::dot(cube_dir(f, DVec2((i + 0.5) / n, (j + 0.5) / n)), kAxis)));
  return CubeMap(n, 1, std::move(data));
}

// E[l.R] under the N = V = R GGX kernel D(h) max(0, R.l): with c = R.h, l.R = 2c^2 - 1 and
// dl = 4 c dh, so m = int (2c^2-1)^2 D c dh / int (2c^2-1) D c dh over theta_h < pi/4.
double linear_response(double alpha) {
  const double a2 = alpha * alpha;
  double num = 0.0, den = 0.0;
  const int steps = 200000;
  for (int s = 0; s < steps; ++s) {
    const double t = (s + 0.5) / steps * (kPiD / 4.0);
    const double c = std::cos(t), lr = 2.0 * c * c - 1.0;
    const double x = c * c * (a2 - 1.0) + 1.0;
    const double w = a2 / (kPiD * x * x) * c * std::sin(t) * lr;
    num += w * lr;
    den += w;
  }
  return num / den;
}

TEST(Prefilter, AlphaPerLevelRoundTrips) {
  for (int levels : {2, 6, 11}) {
    for (int k = 0; k < levels; ++k) {
      const double a = alpha_for_level(k, levels);
      EXPECT_DOUBLE_EQ(a, double(k * k) / double((levels - 1) * (levels - 1)));
      EXPECT_NEAR(level_for_alpha(a, levels), k, 1e-12);
    }
  }
  EXPECT_EQ(level_for_alpha(NAN, 6), 0.0);
  EXPECT_EQ(level_for_alpha(2.0, 6), 5.0);
  EXPECT_EQ(alpha_for_level(3.0, 1), 0.0);
}

TEST(Prefilter, LinearEnvironmentMatchesClosedForm) {
  const CubeMap cube = linear_cube(32);
  PrefilterOptions o;
  o.samples = 1024;
  const PrefilteredMap pm = prefilter_ggx(cube, o);
  ASSERT_EQ(pm.levels(), 6);
  for (int k = 1; k < pm.levels(); ++k) {
    const double m = linear_response(pm.alpha(k));
    const auto& level = static_cast<const CubeMap&>(*pm.level(k));
    const int n = level.size();
    double worst = 0.0;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const DVec3 r = cube_dir(f, DVec2((i + 0.5) / n, (j + 0.5) / n));
          const double got = level.data()[(std::size_t(f) * n + j) * n + i];
          worst = std::max(worst, std::abs(got - (2.0 + m * glm::dot(r, kAxis))));
        }
    EXPECT_LT(worst, 0.01) << "level " << k << " alpha " << pm.alpha(k) << " response " << m;
    // The test can fail: the response of the next level's alpha is visibly different.
    if (k + 1 < pm.levels()) {
      EXPECT_GT(std::abs(linear_response(pm.alpha(k + 1)) - m), 0.03);
    }
  }
}

TEST(Prefilter, ConstantStaysConstantAndLevelZeroIsTheSource) {
  Image image(24, 12, 3);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 24; ++x) {
      float* p = image.pixel(x, y);
      p[0] = 0.5f, p[1] = 1.5f, p[2] = 3.0f;
    }
  const LatLongMap map(image);
  PrefilterOptions o;
  o.samples = 64;
  const PrefilteredMap pm = prefilter_ggx(map, o);
  for (int k = 0; k < pm.levels(); ++k) {
    const Image& level = static_cast<const LatLongMap&>(*pm.level(k)).image();
    EXPECT_EQ(level.width(), std::max(1, 24 >> k));
    for (int y = 0; y < level.height(); ++y)
      for (int x = 0; x < level.width(); ++x) {
        EXPECT_NEAR(level.pixel(x, y)[0], 0.5f, 1e-6f);
        EXPECT_NEAR(level.pixel(x, y)[2], 3.0f, 1e-6f);
      }
  }
  const Color c = pm.lookup(Vec3(0.2f, -0.4f, 1.0f), 0.3f);
  EXPECT_NEAR(c.g, 1.5f, 1e-6f);
  const CubeMap cube = linear_cube(8);
  const PrefilteredMap pc = prefilter_ggx(cube, o);
  const auto& level0 = static_cast<const CubeMap&>(*pc.level(0));
  for (std::size_t i = 0; i < std::size_t(6 * 8 * 8); ++i) EXPECT_EQ(level0.data()[i], cube.data()[i]);
}

TEST(Prefilter, SameBitsForAnyThreadCount) {
  const CubeMap cube = linear_cube(16);
  PrefilterOptions o;
  o.samples = 300;
  std::vector<PrefilteredMap> runs;
  for (int threads : {1, 2, 7}) {
    o.threads = threads;
    runs.push_back(prefilter_ggx(cube, o));
  }
  for (int k = 0; k < 6; ++k) {
    const auto& a = static_cast<const CubeMap&>(*runs[0].level(k));
    for (std::size_t r = 1; r < runs.size(); ++r) {
      const auto& b = static_cast<const CubeMap&>(*runs[r].level(k));
      for (std::size_t i = 0; i < std::size_t(6 * a.size() * a.size()); ++i) ASSERT_EQ(a.data()[i], b.data()[i]);
    }
  }
}

TEST(Prefilter, BadOptionsAndLayoutsAreRefused) {
  const CubeMap cube = linear_cube(4);
  auto refuses = [&](PrefilterOptions o, const char* what) {
    try {
      prefilter_ggx(cube, o);
      ADD_FAILURE() << "accepted bad " << what;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  PrefilterOptions o;
  o.levels = 0;
  refuses(o, "levels");
  o = {};
  o.levels = 17;
  refuses(o, "levels");
  o = {};
  o.samples = 0;
  refuses(o, "samples");
  o = {};
  o.size = 0;
  refuses(o, "size");
  o = {};
  o.size = 1 << 20;
  refuses(o, "size");
  Image image(8, 8, 3, 1.0f);
  const SphereMap sphere(image);
  EXPECT_THROW(prefilter_ggx(sphere, {}), InvalidArgument);
  EXPECT_THROW(PrefilteredMap({}), InvalidArgument);
}

TEST(Prefilter, CancellationStopsTheJob) {
  const CubeMap cube = linear_cube(16);
  Progress progress;
  progress.cancel();
  PrefilterOptions o;
  o.progress = &progress;
  EXPECT_THROW(prefilter_ggx(cube, o), Cancelled);
}

}  // namespace
}  // namespace envmap
