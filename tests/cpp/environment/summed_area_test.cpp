// Summed-area tables and the area filter's cube-edge adjacency (summed_area.h, area_filter.h),
// against brute-force sums over the same texels in long double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "envmap/core/parallel.h"
#include "envmap/environment/area_filter.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/summed_area.h"

namespace envmap {
namespace {

std::vector<float> random_texels(int w, int h, int c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> t(std::size_t(w) * std::size_t(h) * std::size_t(c));
  for (float& v : t) v = u(rng);
  return t;
}

// Overlap of texel [i, i + 1) with [lo, hi].
long double overlap(int i, double lo, double hi) {
  return std::max(0.0L, std::min<long double>(i + 1, hi) - std::max<long double>(i, lo));
}

// Brute force: every texel weighted by its overlap with the rectangle (x wrapping).
std::vector<long double> brute_average(const std::vector<float>& t, int w, int h, int c, double x0, double y0,
                                       double x1, double y1) {
  std::vector<long double> sum(std::size_t(c), 0.0L);
  long double area = 0.0L;
  for (int j = 0; j < h; ++j) {
    const long double wy = overlap(j, y0, y1);
    if (wy == 0.0L) continue;
    for (int i = 0; i < w; ++i) {
      long double wx = 0.0L;
      for (int k = -2; k <= 2; ++k) wx += overlap(i, x0 - k * w, x1 - k * w);
      if (x1 - x0 >= w) wx = 1.0L;
      if (wx == 0.0L) continue;
      area += wx * wy;
      for (int ch = 0; ch < c; ++ch)
        sum[std::size_t(ch)] += wx * wy * t[(std::size_t(j) * std::size_t(w) + std::size_t(i)) * std::size_t(c) + std::size_t(ch)];
    }
  }
  for (long double& s : sum) s /= area;
  return sum;
}

TEST(SummedArea, BoxAveragesEqualBruteForceSums) {
  const int w = 37, h = 23, c = 3;
  const std::vector<float> t = random_texels(w, h, c, 5);
  const SummedAreaTable table(t.data(), w, h, c);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> ix(-w, 2 * w), iy(0, h - 1), len(1, 12);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    // Integer rectangles (1 x 1 ones included), wrapping in x; every third one fractional.
    double x0 = ix(rng), y0 = iy(rng);
    double x1 = x0 + (k % 5 == 0 ? 1 : len(rng)), y1 = std::min(double(h), y0 + (k % 7 == 0 ? 1 : len(rng)));
    if (k % 3 == 0) x0 += frac(rng), x1 += frac(rng), y1 = std::min(double(h), y1 + frac(rng));
    if (k % 97 == 0) x1 = x0 + w + 3;  // wider than the map: every column
    float got[3];
    box_average_wrap_x(table, x0, y0, x1, y1, got);
    const std::vector<long double> want = brute_average(t, w, h, c, x0, y0, x1, y1);
    for (int ch = 0; ch < c; ++ch)
      ASSERT_NEAR(got[ch], double(want[std::size_t(ch)]), 1e-6 * double(want[std::size_t(ch)]))
          << "rect [" << x0 << ", " << x1 << "] x [" << y0 << ", " << y1 << "] channel " << ch;
  }
  // Corner sums are plain sums.
  long double all = 0.0L;
  for (std::size_t i = 0; i < t.size(); i += 3) all += t[i];
  EXPECT_NEAR(table.corner(w, h, 0), double(all), 1e-9);
  EXPECT_EQ(table.corner(0, 5, 1), 0.0);
}

TEST(SummedArea, DoubleTableKeepsSmallDimRectanglesOfABigSunlitMapWhereFloatFails) {
  // 4096 x 2048, background in [0, 1], a 1e4 sun near the origin (so every later corner sum
  // carries it): the average of a small dim rectangle far from the origin.
  const int w = 4096, h = 2048;
  std::vector<float> t = random_texels(w, h, 1, 3);
  for (int j = 10; j < 60; ++j)
    for (int i = 10; i < 60; ++i) t[std::size_t(j) * w + std::size_t(i)] = 1e4f;
  const SummedAreaTable table(t.data(), w, h, 1);
  const double x0 = 4000, y0 = 2000, x1 = 4003, y1 = 2002;
  float got;
  box_average_wrap_x(table, x0, y0, x1, y1, &got);
  const long double want = brute_average(t, w, h, 1, x0, y0, x1, y1)[0];
  EXPECT_NEAR(got, double(want), 1e-6 * double(want));
  // The same four reads from a float table (what the double one avoids) lose the rectangle.
  std::vector<float> row(std::size_t(w + 1), 0.0f), float_sat(std::size_t(w + 1) * std::size_t(h + 1), 0.0f);
  for (int j = 0; j < h; ++j) {
    float acc = 0.0f;
    for (int i = 0; i < w; ++i) {
      acc += t[std::size_t(j) * w + std::size_t(i)];
      float_sat[std::size_t(j + 1) * (w + 1) + std::size_t(i + 1)] = float_sat[std::size_t(j) * (w + 1) + std::size_t(i + 1)] + acc;
    }
  }
  auto s = [&](int i, int j) { return float_sat[std::size_t(j) * (w + 1) + std::size_t(i)]; };
  const float float_avg = (s(4003, 2002) - s(4000, 2002) - s(4003, 2000) + s(4000, 2000)) / 6.0f;
  EXPECT_GT(std::abs(float_avg - double(want)), 1e-2 * double(want)) << float_avg << " vs " << double(want);
}

TEST(SummedArea, CubeNeighboursAreMutual) {
  for (int f = 0; f < 6; ++f) {
    for (int e = 0; e < 4; ++e) {
      const CubeNeighbour& nb = cube_neighbour(f, e);
      EXPECT_NE(nb.face, f);
      const CubeNeighbour& back = cube_neighbour(nb.face, nb.edge);
      EXPECT_EQ(back.face, f) << f << " " << e;
      EXPECT_EQ(back.edge, e) << f << " " << e;
      EXPECT_EQ(back.flipped, nb.flipped) << f << " " << e;
    }
  }
  // One edge by hand (mapping.h's cross): +Z's right edge (s = 1) is +X's left edge, same rows.
  EXPECT_EQ(cube_neighbour(4, 1).face, 0);
  EXPECT_EQ(cube_neighbour(4, 1).edge, 0);
  EXPECT_FALSE(cube_neighbour(4, 1).flipped);
}

TEST(SummedArea, ConcurrentFirstAreaReadsBuildTablesOnceAndAgree) {
  std::vector<float> texels = random_texels(256, 128, 3, 9);
  Image img(256, 128, 3);
  std::copy(texels.begin(), texels.end(), img.data());
  const LatLongMap latlong{Image(img)};
  const CubeMap cube(64, 3, FloatBuffer(texels.begin(), texels.begin() + 6 * 64 * 64 * 3));
  const std::size_t n = 20000;
  std::vector<Color> parallel(2 * n);
  auto dir = [](std::size_t k) {
    const float a = 0.61803f * float(k), b = 0.1f + 0.0001f * float(k);
    return Vec3(std::cos(a) * std::sin(b * 7), std::cos(b * 7), std::sin(a) * std::sin(b * 7));
  };
  auto cone = [](std::size_t k) { return 0.01f + 0.02f * float(k % 9); };
  parallel_for(n, 64, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      parallel[k] = latlong.sample(dir(k), Filter::Area, cone(k));
      parallel[n + k] = cube.sample(dir(k), Filter::Area, cone(k));
    }
  });
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(parallel[k], latlong.sample(dir(k), Filter::Area, cone(k))) << k;
    ASSERT_EQ(parallel[n + k], cube.sample(dir(k), Filter::Area, cone(k))) << k;
  }
}

}  // namespace
}  // namespace envmap
