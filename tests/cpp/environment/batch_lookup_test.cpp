// sample_batch (environment_map.h) against the one-direction lookups it stands for, bit for bit,
// and latlong_uv_batch (fast_latlong.h) against latlong_uv_fast and libm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/simd_path.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/fast_latlong.h"
#include "envmap/environment/flat_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/latlong_batch.h"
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

constexpr SimdPath kSimdPaths[] = {SimdPath::Baseline, SimdPath::Avx2};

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
  const CubeMap cube(16, 3, FloatBuffer(faces.data(), faces.data() + faces.size()));
  expect_batch_equals_single(*cube.with_transform(r, 0.5f), "rotated, scaled cube");
}

TEST(EnvBatchLookup, OtherMapsAnswerBatchesByTheirSingleLookups) {
  const Image faces = random_image(8, 6 * 8, 2, 8);
  expect_batch_equals_single(CubeMap(8, 2, FloatBuffer(faces.data(), faces.data() + faces.size())), "cube");
  expect_batch_equals_single(SphereMap(random_image(32, 32, 3, 9)), "sphere");
  expect_batch_equals_single(AngularMap(random_image(32, 32, 4, 10)), "angular");
}

TEST(EnvBatchLookup, UvBatchIsBitIdenticalToOneAtATimeAndCloseToLibm) {
  const Directions d = test_directions(100000, 1.0f);
  const std::size_t n = d.x.size();
  std::vector<float> u(n), v(n);
  latlong_uv_batch(d.x.data(), d.y.data(), d.z.data(), n, u.data(), v.data());
  // Every instruction-set path gives the same bits (simd_path.h).
  for (SimdPath path : kSimdPaths) {
    std::vector<float> u_path(n, -1.0f), v_path(n, -1.0f);
    latlong_uv_batch(d.x.data(), d.y.data(), d.z.data(), n, u_path.data(), v_path.data(), path);
    for (std::size_t k = 0; k < n; ++k) {
      if (std::isnan(u[k])) continue;  // NaN in, NaN or any value out
      ASSERT_EQ(u_path[k], u[k]) << "path " << int(path) << ", direction " << k;
      ASSERT_EQ(v_path[k], v[k]) << "path " << int(path) << ", direction " << k;
    }
  }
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

// read_latlong_batch (latlong_batch.h) on each instruction-set path against bilinear_flat and
// trilinear()'s blend one read at a time, for C channels: random coordinates, the wrap and clamp
// edges, every level (the last ones 1 texel tall), blends, invalid reads, a chunk boundary
// (count > 256), and runs of reads of one level (as a conversion makes them), some with an
// invalid read or without blends.
template <int C>
void expect_reads_match_one_at_a_time() {
  const Image image = random_image(40, 20, C, 12);  // not a power of two: max(1, W >> l) rounds
  const FlatPyramid pyramid(image);
  std::vector<FlatLevel> levels;
  for (int l = 0; l < pyramid.levels(); ++l) levels.push_back(pyramid.level(l));
  const int last = pyramid.levels() - 1;
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> u, v, blend;
  std::vector<int> level;
  auto add = [&](float uu, float vv, int l, float w) { u.push_back(uu), v.push_back(vv), level.push_back(l), blend.push_back(w); };
  for (int k = 0; k < 700; ++k) {
    const int l = int(unit(rng) * float(last + 1)) % (last + 1);
    add(unit(rng), unit(rng), l, l < last && k % 3 ? unit(rng) : 0.0f);
  }
  for (float uu : {0.0f, 1e-9f, 0.5f / 40.0f, 0.999999f, 1.0f})
    for (float vv : {0.0f, 1e-9f, 0.999999f, 1.0f})
      for (int l = 0; l <= last; ++l) add(uu, vv, l, l < last ? 0.25f : 0.0f);
  add(0.3f, 0.3f, -1, 0.5f);  // invalid: zeros
  add(NAN, NAN, -1, 0.0f);    // invalid with NaN coordinates (never converted)
  for (int l = 0; l <= last; ++l) {
    for (int k = 0; k < 37; ++k) add(unit(rng), unit(rng), l, l < last && k % 4 ? unit(rng) : 0.0f);
    for (int k = 0; k < 16; ++k) add(unit(rng), unit(rng), l, 0.0f);  // a run without blends
    for (int k = 0; k < 8; ++k) add(unit(rng), unit(rng), k == 5 ? -1 : l, l < last ? 0.5f : 0.0f);
  }
  const std::size_t n = u.size();
  for (SimdPath path : kSimdPaths) {
    std::vector<float> out(C * n, -1.0f);
    read_latlong_batch(levels.data(), int(levels.size()), C, LatLongReads{u.data(), v.data(), level.data(), blend.data()},
                       n, out.data(), path);
    for (std::size_t k = 0; k < n; ++k) {
      float expected[C] = {};
      if (level[k] >= 0) {
        const FlatLevel& a = levels[std::size_t(level[k])];
        bilinear_flat<C, true>(a, u[k] * float(a.width), v[k] * float(a.height), expected);
        if (blend[k] > 0.0f) {
          const FlatLevel& b = levels[std::size_t(level[k] + 1)];
          float next[C];
          bilinear_flat<C, true>(b, u[k] * float(b.width), v[k] * float(b.height), next);
          for (int c = 0; c < C; ++c) expected[c] += blend[k] * (next[c] - expected[c]);
        }
      }
      for (int c = 0; c < C; ++c)
        ASSERT_EQ(out[C * k + std::size_t(c)], expected[c])
            << C << " channels, path " << int(path) << ", read " << k << " (u " << u[k] << ", v " << v[k]
            << ", level " << level[k] << ", blend " << blend[k] << "), channel " << c;
    }
  }
}

TEST(EnvBatchLookup, LatLongReadBatchIsBitIdenticalToOneBilinearReadAtATime) {
  expect_reads_match_one_at_a_time<1>();
  expect_reads_match_one_at_a_time<2>();
  expect_reads_match_one_at_a_time<3>();
  expect_reads_match_one_at_a_time<4>();
  const Image image = random_image(40, 20, 3, 12);
  const FlatPyramid pyramid(image);
  std::vector<FlatLevel> levels;
  for (int l = 0; l < pyramid.levels(); ++l) levels.push_back(pyramid.level(l));
  const std::size_t n = 3;
  const std::vector<float> u(n, 0.5f), v(n, 0.5f), blend(n, 0.0f);
  const std::vector<int> level(n, 0);
  // Levels not of the pyramid's sizes are refused (the kernel computes them).
  std::vector<FlatLevel> wrong = levels;
  wrong[1].width += 1;
  std::vector<float> out(3 * n);
  EXPECT_THROW(read_latlong_batch(wrong.data(), int(wrong.size()), 3,
                                  LatLongReads{u.data(), v.data(), level.data(), blend.data()}, n, out.data()),
               Error);
}

// plan_latlong_reads on each path against sampling.h's rules written out: valid_direction,
// level_of for bilinear reads, trilinear()'s floor and fraction (NaN, negative and huge lods too).
TEST(EnvBatchLookup, ReadPlanFollowsLevelOfAndTrilinear) {
  Directions d = test_directions(500, 9.0f);
  const std::size_t n = d.x.size();
  std::vector<float> lod = d.level;
  lod[0] = NAN, lod[1] = -2.0f, lod[2] = 1e30f, lod[3] = 7.0f, lod[4] = 6.999f, lod[5] = 0.0f;
  const int levels = 8;
  for (bool tri : {false, true}) {
    for (SimdPath path : kSimdPaths) {
      std::vector<int> level(n, -7);
      std::vector<float> blend(n, -7.0f);
      plan_latlong_reads(d.x.data(), d.y.data(), d.z.data(), lod.data(), n, levels, tri, level.data(), blend.data(),
                         path);
      for (std::size_t k = 0; k < n; ++k) {
        int expected_level = -1;
        float expected_blend = 0.0f;
        if (valid_direction(Vec3(d.x[k], d.y[k], d.z[k]))) {
          const float l = lod[k];
          if (!tri) {
            expected_level = level_of(l, levels);
          } else {
            const float t = l > 0.0f ? l : 0.0f;
            expected_level = t >= float(levels - 1) ? levels - 1 : int(t);
            expected_blend = t >= float(levels - 1) ? 0.0f : t - float(expected_level);
          }
        }
        ASSERT_EQ(level[k], expected_level) << "trilinear " << tri << ", path " << int(path) << ", lookup " << k;
        ASSERT_EQ(blend[k], expected_blend) << "trilinear " << tri << ", path " << int(path) << ", lookup " << k;
      }
    }
  }
}

}  // namespace
}  // namespace envmap
