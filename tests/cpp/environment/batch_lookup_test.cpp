// sample_batch (environment_map.h) against the one-direction lookups it stands for, bit for bit,
// and latlong_uv_batch (fast_latlong.h) against latlong_uv_fast and libm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "envmap/environment/cube_map.h"
#include "envmap/environment/fast_latlong.h"
#include "envmap/environment/flat_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

Image random_image(int w, int h, int c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(w, h, c);
  for (std::size_t k = 0; k < img.size(); ++k) img.data()[k] = u(rng);
  return img;
}

// Directions that reach every branch: random ones (not unit length), the axes and the
// lat-long seam (u = 0 and 1) and poles, the cube's edges and corners, and invalid ones.
struct Directions {
  std::vector<float> x, y, z, level;
};
Directions test_directions(std::size_t random_count, float max_level) {
  Directions d;
  std::mt19937 rng(11);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> l(0.0f, max_level);
  auto add = [&](float x, float y, float z) {
    d.x.push_back(x), d.y.push_back(y), d.z.push_back(z), d.level.push_back(l(rng));
  };
  for (std::size_t k = 0; k < random_count; ++k) {
    const float s = std::exp(g(rng));
    add(s * g(rng), s * g(rng), s * g(rng));
  }
  for (float a : {-1.0f, 1.0f}) {
    add(a, 0, 0), add(0, a, 0), add(0, 0, a), add(-0.0f, a, -1.0f), add(0.0f, a, -1.0f);
    add(a, a, 0), add(a, 0, a), add(0, a, a), add(a, a, a), add(a, -a, a), add(1e-30f * a, 1.0f, 0.0f);
  }
  add(0, 0, 0), add(NAN, 0, 1), add(INFINITY, 0, 0), add(-0.0f, -0.0f, -0.0f);
  return d;
}

void expect_batch_equals_single(const EnvironmentMap& map, const char* what) {
  const Directions d = test_directions(3000, float(map.mip_levels()));
  const std::size_t n = d.x.size(), c = std::size_t(map.channels());
  for (Filter filter : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area}) {
    if (filter == Filter::Area && map.layout() != Layout::LatLong && map.layout() != Layout::Cube) continue;
    for (LevelBy by : {LevelBy::Lod, LevelBy::Cone}) {
      for (bool levels : {false, true}) {
        // Cones from lods: lod l is the cone texel_angle 2^l (0 and beyond the last level included).
        std::vector<float> level(n);
        for (std::size_t k = 0; k < n; ++k)
          level[k] = by == LevelBy::Lod ? d.level[k] : map.texel_angle() * std::exp2(d.level[k] - 1.0f);
        std::vector<float> batch(n * c, -1.0f), single(c);
        map.sample_batch(DirectionArrays{d.x.data(), d.y.data(), d.z.data()}, n, filter, by,
                         levels ? level.data() : nullptr, batch.data());
        for (std::size_t k = 0; k < n; ++k) {
          const Vec3 dir(d.x[k], d.y[k], d.z[k]);
          const float l = levels ? level[k] : 0.0f;
          if (by == LevelBy::Cone) {
            map.sample_cone_into(dir, filter, l, single.data());
          } else {
            map.sample_lod_into(dir, filter, l, single.data());
          }
          for (std::size_t ch = 0; ch < c; ++ch)
            ASSERT_EQ(batch[k * c + ch], single[ch])
                << what << ", filter " << filter_name(filter) << ", direction " << k << " (" << dir.x << ", "
                << dir.y << ", " << dir.z << "), level " << l << ", channel " << ch;
        }
      }
    }
  }
}

TEST(EnvBatchLookup, LatLongBatchIsBitIdenticalToSingleLookups) {
  for (int channels = 1; channels <= 4; ++channels) {
    const LatLongMap map(random_image(64, 32, channels, unsigned(channels)));
    expect_batch_equals_single(map, "lat-long");
  }
  const LatLongMap odd(random_image(37, 11, 3, 7));  // odd sizes: box-filtered levels
  expect_batch_equals_single(odd, "odd lat-long");
}

TEST(EnvBatchLookup, RotatedAndScaledViewsAreBitIdenticalToo) {
  const LatLongMap map(random_image(64, 32, 3, 5));
  const Mat3 r = Mat3(glm::rotate(Mat4(1.0f), 0.7f, glm::normalize(Vec3(1.0f, 2.0f, -0.5f))));
  expect_batch_equals_single(*map.with_transform(r, 2.5f), "rotated, scaled lat-long");
  const Image faces = random_image(16, 6 * 16, 3, 6);
  const CubeMap cube(16, 3, std::vector<float>(faces.data(), faces.data() + faces.size()));
  expect_batch_equals_single(*cube.with_transform(r, 0.5f), "rotated, scaled cube");
}

TEST(EnvBatchLookup, OtherMapsAnswerBatchesByTheirSingleLookups) {
  const Image faces = random_image(8, 6 * 8, 2, 8);
  expect_batch_equals_single(CubeMap(8, 2, std::vector<float>(faces.data(), faces.data() + faces.size())), "cube");
  expect_batch_equals_single(SphereMap(random_image(32, 32, 3, 9)), "sphere");
  expect_batch_equals_single(AngularMap(random_image(32, 32, 4, 10)), "angular");
}

TEST(EnvBatchLookup, UvBatchIsBitIdenticalToOneAtATimeAndCloseToLibm) {
  const Directions d = test_directions(100000, 1.0f);
  const std::size_t n = d.x.size();
  std::vector<float> u(n), v(n);
  latlong_uv_batch(d.x.data(), d.y.data(), d.z.data(), n, u.data(), v.data());
  double worst_u = 0.0, worst_v = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 dir(d.x[k], d.y[k], d.z[k]);
    if (!std::isfinite(dir.x) || !std::isfinite(dir.y) || !std::isfinite(dir.z)) continue;
    const Vec2 one = latlong_uv_fast(dir);
    ASSERT_EQ(u[k], one.x) << "direction " << k;
    ASSERT_EQ(v[k], one.y) << "direction " << k;
    const DVec2 exact = latlong_uv(DVec3(dir));  // libm, double
    double du = std::abs(double(u[k]) - exact.x);
    du = std::min(du, 1.0 - du);  // u wraps
    worst_u = std::max(worst_u, du);
    worst_v = std::max(worst_v, std::abs(double(v[k]) - exact.y));
  }
  // fast_latlong.h states these bounds: float rounding of u, v (ulp 6e-8 near 1) dominates.
  EXPECT_LT(worst_u, 1.5e-7) << "max |u - u_exact| = " << worst_u;
  EXPECT_LT(worst_v, 1.5e-7) << "max |v - v_exact| = " << worst_v;
  EXPECT_EQ(fast_atan2(0.0f, -0.0f), std::atan2(0.0f, -0.0f));
  EXPECT_EQ(fast_atan2(-0.0f, -0.0f), std::atan2(-0.0f, -0.0f));
  EXPECT_TRUE(std::signbit(fast_atan2(-0.0f, 0.0f)));
  EXPECT_FALSE(std::signbit(fast_atan2(0.0f, 0.0f)));
}

}  // namespace
}  // namespace envmap
