// Conversions between lat-long, cube and sphere maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

// A smooth environment (RGB): low-order functions of direction, so bilinear error is O(h^2).
Vec3 smooth(const Vec3& d_in) {
  const Vec3 d = glm::normalize(d_in);
  return {0.5f + 0.5f * d.x, 0.5f + 0.25f * d.y + 0.2f * d.x * d.z, 1.0f + 0.5f * d.z * d.z - 0.3f * d.y};
}

std::shared_ptr<LatLongMap> smooth_latlong(int w) {
  Image img(w, w / 2, 3);
  for (int j = 0; j < w / 2; ++j)
    for (int i = 0; i < w; ++i)
      img.set_rgb(i, j, smooth(latlong_dir(Vec2((i + 0.5f) / w, (j + 0.5f) / (w / 2)))));
  return std::make_shared<LatLongMap>(std::move(img));
}

// Largest |map(d) - smooth(d)| over random directions, away from the lat-long poles
// (|d.y| < 0.99, 8 degrees) and from the sphere map's rim (eye r.z > -0.8), and over all directions.
struct Errors {
  float away = 0.0f, everywhere = 0.0f;
};
Errors worst_error(const EnvironmentMap& map, bool skip_sphere_rim) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g;
  Errors worst;
  for (int k = 0; k < 40000; ++k) {
    const Vec3 d = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
    if (skip_sphere_rim && d.z < -0.8f) continue;
    const Vec3 e = glm::abs(map.sample(d, Filter::Bilinear) - smooth(d));
    const float m = std::max({e.x, e.y, e.z});
    worst.everywhere = std::max(worst.everywhere, m);
    if (std::abs(d.y) < 0.99f) worst.away = std::max(worst.away, m);
  }
  return worst;
}

TEST(EnvConvert, ConstantStaysConstantInEveryConversion) {
  const auto c = make_constant_environment(Color(0.5f, 1.0f, 2.0f));
  const auto cube = to_cube(*c, 8);
  const auto sphere = to_sphere(*cube, 16);
  const auto back = to_latlong(*sphere, 32);
  for (const EnvironmentMap* m :
       {static_cast<const EnvironmentMap*>(cube.get()), static_cast<const EnvironmentMap*>(sphere.get()),
        static_cast<const EnvironmentMap*>(back.get())}) {
    for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0.3f, 0.4f, -0.8f), Vec3(-1, 1, 1)}) {
      const Color v = m->sample(d, Filter::Trilinear, 0.3f);
      EXPECT_NEAR(v.r, 0.5f, 1e-6f);
      EXPECT_NEAR(v.g, 1.0f, 1e-6f);
      EXPECT_NEAR(v.b, 2.0f, 1e-6f);
    }
  }
}

TEST(EnvConvert, SmoothEnvironmentSurvivesEveryPairOfLayouts) {
  // Source lat-long 512 wide (texel 0.7 degrees). Each conversion reads the source over the
  // output texel's footprint (a blur about one output texel wide) and the check reads the result
  // bilinearly; on a function with second derivative <= ~1.5 both are O(h^2): with h <= 0.05 rad
  // (2 texels of a 64^2 face near its centre) h^2 * 1.5 / 8 < 5e-4 per step. Within a texel of
  // a cube corner the missing fourth texel is the mean of the three that meet there (sampling.h):
  // a first-order term, about a quarter weight times |grad f| <= 0.6 times the corner texel's
  // 1.7 texel-widths of 0.0137 rad, ~ 2e-3 for N = 64; 3e-3 bounds both after two conversions.
  // That holds more than 8 degrees from the lat-long poles. Within half a texel of a pole the
  // read clamps v (docs/conventions.md) and interpolates along the first ring of texels, whose values
  // differ from the pole's by |grad f| * (half a texel): first order, <= 0.6 * pi / 256 =
  // 7.4e-3 for the 256-wide outputs; 1e-2 bounds that.
  const auto latlong = smooth_latlong(512);
  const auto cube = to_cube(*latlong, 64);
  const auto sphere = to_sphere(*latlong, 256);
  const struct {
    const char* name;
    std::shared_ptr<EnvironmentMap> map;
    bool sphere;
  } cases[] = {{"latlong", latlong, false},
               {"cube", cube, false},
               {"sphere", sphere, true},
               {"cube from sphere", to_cube(*sphere, 64), true},
               {"latlong from cube", to_latlong(*cube, 256), false},
               {"sphere from cube", to_sphere(*cube, 256), true},
               {"latlong from sphere", to_latlong(*sphere, 256), true}};
  for (const auto& c : cases) {
    const Errors e = worst_error(*c.map, c.sphere);
    EXPECT_LT(e.away, 3e-3f) << c.name;
    EXPECT_LT(e.everywhere, 1e-2f) << c.name;
  }
}

TEST(EnvConvert, SameSizeLatLongRoundTripIsNearlyExact) {
  // Output texel centres land on source texel centres and the footprint ratio is 1 (lod 0).
  const auto src = smooth_latlong(64);
  const auto out = to_latlong(*src, 64);
  float worst = 0.0f;
  for (std::size_t k = 0; k < src->image().size(); ++k)
    worst = std::max(worst, std::abs(src->image().data()[k] - out->image().data()[k]));
  EXPECT_LT(worst, 1e-4f);
}

TEST(EnvConvert, SphereMapViewRotatesTheEnvironment) {
  // A view turned 90 degrees about y (eye -z = world +x): the sphere-map centre (eye +z, back
  // towards the viewer) then shows world -x.
  const auto latlong = smooth_latlong(256);
  const Mat3 eye_from_world = Mat3(glm::rotate(glm::mat4(1.0f), kPi / 2, Vec3(0, 1, 0)));
  ASSERT_NEAR(glm::length(eye_from_world * Vec3(1, 0, 0) - Vec3(0, 0, -1)), 0.0f, 1e-6f);
  const auto sphere = to_sphere(*latlong, 128, eye_from_world);
  const Color centre = sphere->image().rgb(64, 64);  // near s = t = 0.5
  const Vec3 expect = smooth(Vec3(-1, 0, 0));
  EXPECT_NEAR(centre.r, expect.x, 2e-2f);
  EXPECT_NEAR(centre.g, expect.y, 2e-2f);
  EXPECT_NEAR(sphere->sample(Vec3(-1, 0, 0), Filter::Bilinear).r, expect.x, 2e-3f);
  EXPECT_THROW(to_sphere(*latlong, 16, Mat3(2.0f)), InvalidArgument);
}

TEST(EnvConvert, OutputDoesNotDependOnThreadCount) {
  const auto src = smooth_latlong(128);
  const auto one = to_cube(*src, 24, nullptr, 1);
  const auto many = to_cube(*src, 24, nullptr, 0);
  const std::size_t n = 6 * 24 * 24 * 3;
  EXPECT_TRUE(std::equal(one->data(), one->data() + n, many->data()));
}

TEST(EnvConvert, ProgressReachesOneAndCancellationStops) {
  const auto src = smooth_latlong(64);
  Progress progress;
  to_cube(*src, 16, &progress);
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);
  Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(to_latlong(*src, 64, &cancelled), Cancelled);
}

// convert.h's rule written out for one output texel: k x k' sub-texels by supersampling_for(), each
// read at its centre with trilinear filtering at the sub-texel's cone, averaged. `dir(x, y)` is the
// layout's direction at continuous pixel coordinates, `extent` the texel's angular size.
template <typename Dir>
Vec3 texel_by_the_rule(const EnvironmentMap& src, int i, int j, Vec2 extent, const Dir& dir) {
  const int kx = supersampling_for(extent.x / src.texel_angle()), ky = supersampling_for(extent.y / src.texel_angle());
  const float cone = std::sqrt(extent.x * extent.y / float(kx * ky));
  Vec3 sum(0.0f);
  for (int b = 0; b < ky; ++b)
    for (int a = 0; a < kx; ++a)
      sum += src.sample(dir(float(i) + (float(a) + 0.5f) / float(kx), float(j) + (float(b) + 0.5f) / float(ky)),
                             Filter::Trilinear, cone);
  return sum / float(kx * ky);
}

// A w x h RGB lat-long map of uniform random values: any misplaced read shows.
LatLongMap random_latlong(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Image image(w, h, 3);
  for (std::size_t k = 0; k < image.size(); ++k) image.data()[k] = unit(rng);
  return LatLongMap(std::move(image));
}

// Every `row_step`-th row of a conversion of src against texel_by_the_rule, to `tolerance`.
void expect_cube_by_the_rule(const LatLongMap& src, int n, int row_step, float tolerance) {
  const auto cube = to_cube(src, n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; j += row_step)
      for (int i = 0; i < n; ++i) {
        const Vec2 extent(cube_texel_angle(n, 2.0f * (float(i) + 0.5f) / float(n) - 1.0f,
                                           2.0f * (float(j) + 0.5f) / float(n) - 1.0f));
        const Vec3 expected = texel_by_the_rule(src, i, j, extent, [&](float x, float y) {
          return cube_point(f, Vec2(x / float(n), y / float(n)));
        });
        const float* got = cube->level(0).texel(f, i, j);
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(got[c], expected[c], tolerance)
              << "cube " << n << " face " << f << " (" << i << ", " << j << ")";
      }
}

void expect_latlong_by_the_rule(const LatLongMap& src, int w, int row_step, float tolerance) {
  const int h = w / 2;
  const auto latlong = to_latlong(src, w);
  for (int j = 0; j < h; j += row_step)
    for (int i = 0; i < w; ++i) {
      const float theta = kPi * (float(j) + 0.5f) / float(h);
      const Vec2 extent(2.0f * kPi / float(w) * std::sin(theta), kPi / float(h));
      const Vec3 expected = texel_by_the_rule(
          src, i, j, extent, [&](float x, float y) { return latlong_dir(Vec2(x / float(w), y / float(h))); });
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(latlong->image().at(i, j, c), expected[c], tolerance)
            << "lat-long " << w << " (" << i << ", " << j << ")";
    }
}

// Every texel of downsizing conversions (1 to 64 sub-samples a texel, mixed within a row) is the
// mean of its sub-samples' reads.
TEST(EnvConvert, DownsizedTexelsAreTheMeanOfTheirSubSampleReads) {
  const LatLongMap src = random_latlong(512, 256, 5);
  expect_cube_by_the_rule(src, 6, 1, 1e-5f);   // 8 x 8 sub-samples at every texel
  expect_cube_by_the_rule(src, 24, 1, 1e-5f);  // 2 x 2 to 4 x 4
  expect_latlong_by_the_rule(src, 32, 1, 1e-5f);  // 1 x 8 sub-samples at the poles, 8 x 8 at the equator
}

// Upsizing: every texel is one read at its centre (a stretch's directions made at once,
// CubeOut / LatLongOut::centres), on a map where a direction off by one texel shows.
TEST(EnvConvert, UpsizedTexelsAreOneReadAtTheirCentre) {
  const LatLongMap src = random_latlong(64, 32, 6);
  expect_cube_by_the_rule(src, 300, 7, 0.0f);  // two stretches a row, the second one short; exact
  // The lat-long centres' sines and cosines come from double-precision tables.
  expect_latlong_by_the_rule(src, 600, 7, 1e-5f);
}

// Filtering finite values can overflow (+-3e38 side by side); the converted map then refuses its
// values, as any map does, though the conversion checks its output itself as it writes it.
TEST(EnvConvert, OverflowingOutputIsRefused) {
  Image image(64, 32, 1);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) image.data()[j * 64 + i] = (i + j) % 2 ? 3e38f : -3e38f;
  const LatLongMap src(std::move(image));
  auto message = [](auto convert) -> std::string {
    try {
      convert();
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "no exception";
  };
  const std::string cube = message([&] { to_cube(src, 8); }), latlong = message([&] { to_latlong(src, 16); });
  EXPECT_EQ(cube.rfind("cube map: ", 0), 0u) << cube;
  EXPECT_NE(cube.find(" values are not finite"), std::string::npos) << cube;
  EXPECT_EQ(latlong.rfind("lat-long map: ", 0), 0u) << latlong;
  const std::string sphere = message([&] { to_sphere(src, 8); });
  EXPECT_EQ(sphere.rfind("sphere map: ", 0), 0u) << sphere;
}

TEST(EnvConvert, SupersamplingGrowsWithTheDownsizingRatio) {
  EXPECT_EQ(supersampling_for(0.5f), 1);
  EXPECT_EQ(supersampling_for(2.0f), 1);
  EXPECT_EQ(supersampling_for(2.1f), 2);
  EXPECT_EQ(supersampling_for(7.0f), 4);
  EXPECT_EQ(supersampling_for(100.0f), 8);
  EXPECT_EQ(supersampling_for(NAN), 1);
  // ceil(ratio / 2) up to 16, exactly at the integers too.
  for (float ratio = 2.0f; ratio < 16.0f; ratio = std::nextafter(ratio, 17.0f) + 0.001f)
    ASSERT_EQ(supersampling_for(ratio), ratio > 2.0f ? int(std::ceil(ratio * 0.5f)) : 1) << ratio;
  for (int twice = 4; twice <= 32; ++twice)
    EXPECT_EQ(supersampling_for(float(twice) * 0.5f), std::min(8, (twice + 3) / 4)) << float(twice) * 0.5f;
  EXPECT_EQ(supersampling_for(16.0f), 8);
  EXPECT_EQ(supersampling_for(15.99f), 8);
}

TEST(EnvConvert, RejectsAbsurdSizes) {
  const auto src = smooth_latlong(16);
  EXPECT_THROW(to_latlong(*src, 0), InvalidArgument);
  EXPECT_THROW(to_latlong(*src, 33), InvalidArgument);
  EXPECT_THROW(to_cube(*src, 0), InvalidArgument);
  EXPECT_THROW(to_cube(*src, 1 << 20), InvalidArgument);
  EXPECT_THROW(to_sphere(*src, -1), InvalidArgument);
}

}  // namespace
}  // namespace envmap
