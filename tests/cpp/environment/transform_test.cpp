// A map's to_world and scale (environment_map.h): applied at lookup on every path, shared texels,
// identity bit-identical, conversions bake them, bad values named.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/flat_map.h"

namespace envmap {
namespace {

constexpr int kW = 16, kH = 8;

// Texel (i, j) holds (i, j, i + 100 j): every texel distinct.
Image indexed_image() {
  Image img(kW, kH, 3);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) img.set_rgb(i, j, Color(float(i), float(j), float(i + 100 * j)));
  return img;
}

Vec3 texel_dir(int i, int j) { return latlong_dir(Vec2((i + 0.5f) / kW, (j + 0.5f) / kH)); }

Mat3 quarter_turn_y(double degrees) { return Mat3(rotate(degrees, Vec3(0.0f, 1.0f, 0.0f))); }

TEST(MapTransform, QuarterTurnAboutYReadsAQuarterWidthFurtherAlongU) {
  const LatLongMap plain(indexed_image());
  const auto turned = plain.with_transform(quarter_turn_y(90.0), 1.0f);
  const auto back = plain.with_transform(quarter_turn_y(-90.0), 1.0f);
  const LatLongMap* fast = turned->as_lat_long();
  ASSERT_NE(fast, nullptr);
  for (int j = 0; j < kH; ++j) {
    for (int i = 0; i < kW; ++i) {
      const Vec3 d = texel_dir(i, j);
      // +90 about +y: world direction at u reads the file at u + 1/4 (conventions.md).
      const Color want(float((i + kW / 4) % kW), float(j), float((i + kW / 4) % kW + 100 * j));
      const Color want_back(float((i + 3 * kW / 4) % kW), float(j), float((i + 3 * kW / 4) % kW + 100 * j));
      EXPECT_EQ(turned->sample(d, Filter::Nearest), want) << i << "," << j;
      EXPECT_EQ(turned->sample_lod(d, Filter::Nearest, 0.0f), want);
      EXPECT_EQ(fast->sample_level0_rgb(d, Filter::Nearest), want);
      EXPECT_EQ(back->sample(d, Filter::Nearest), want_back);
    }
  }
}

TEST(MapTransform, IdentityAndUnitScaleAreBitIdentical) {
  const LatLongMap plain(indexed_image());
  const auto same = plain.with_transform(Mat3(1.0f), 1.0f);
  EXPECT_FALSE(same->rotated());
  EXPECT_FALSE(same->scaled());
  for (int k = 0; k < 200; ++k) {
    const Vec3 d(std::sin(0.37f * k), std::cos(0.91f * k), std::sin(1.3f * k + 0.2f));
    for (Filter f : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area}) {
      EXPECT_EQ(same->sample(d, f, 0.1f), plain.sample(d, f, 0.1f));
      EXPECT_EQ(same->as_lat_long()->sample_level0_rgb(d, f), plain.sample_level0_rgb(d, f));
    }
  }
}

TEST(MapTransform, ScaleMultipliesColourNotAlpha) {
  Image rgba(2, 1, 4);
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 4; ++c) rgba.at(x, 0, c) = 0.25f * float(c + 1);
  const auto map = LatLongMap(std::move(rgba)).with_transform(Mat3(1.0f), 3.0f);
  float out[4];
  map->sample_lod_into(Vec3(0.0f, 0.0f, 1.0f), Filter::Bilinear, 0.0f, out);
  EXPECT_FLOAT_EQ(out[0], 0.75f);
  EXPECT_FLOAT_EQ(out[2], 2.25f);
  EXPECT_FLOAT_EQ(out[3], 1.0f);  // alpha untouched
}

TEST(MapTransform, ViewsShareTheTexels) {
  const LatLongMap plain(indexed_image());
  const auto turned = plain.with_transform(quarter_turn_y(90.0), 2.0f);
  EXPECT_EQ(static_cast<const LatLongMap&>(*turned).image().data(), plain.image().data());
  const CubeMap cube(4, 1, FloatBuffer(6 * 16, 1.0f));
  const auto cube_view = cube.with_transform(quarter_turn_y(30.0), 1.0f);
  EXPECT_EQ(static_cast<const CubeMap&>(*cube_view).data(), cube.data());
  const SphereMap sphere(Image(4, 4, 3));
  const auto sphere_view = sphere.with_transform(quarter_turn_y(30.0), 1.0f);
  EXPECT_EQ(static_cast<const SphereMap&>(*sphere_view).image().data(), sphere.image().data());
}

TEST(MapTransform, ConversionBakesRotationAndScale) {
  Image smooth(64, 32, 3);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) {
      const Vec3 d = latlong_dir(Vec2((i + 0.5f) / 64, (j + 0.5f) / 32));
      smooth.set_rgb(i, j, Color(1.0f + d.x, 1.0f + d.y, 1.0f + d.z));
    }
  const auto source = std::make_shared<LatLongMap>(std::move(smooth));
  const auto turned = source->with_transform(quarter_turn_y(90.0), 2.0f);
  const auto baked = to_cube(*turned, 16);
  EXPECT_FALSE(baked->rotated());
  for (int k = 0; k < 50; ++k) {
    const Vec3 d = glm::normalize(Vec3(std::sin(0.7f * k), 0.3f * std::cos(1.1f * k), std::cos(0.7f * k)));
    const Color want = 2.0f * source->sample(glm::transpose(quarter_turn_y(90.0)) * d, Filter::Bilinear);
    const Color got = baked->sample(d, Filter::Bilinear);
    EXPECT_NEAR(got.r, want.r, 0.02f) << k;
    EXPECT_NEAR(got.b, want.b, 0.02f) << k;
  }
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(MapTransform, BadValuesNameTheField) {
  const LatLongMap plain(indexed_image());
  const Mat3 stretched(2.0f);
  Mat3 nan_matrix(1.0f);
  nan_matrix[1][1] = std::nanf("");
  EXPECT_NE(message_of([&] { plain.with_transform(stretched, 1.0f); }).find("to_world: expected a rotation"),
            std::string::npos);
  EXPECT_NE(message_of([&] { plain.with_transform(nan_matrix, 1.0f); }).find("to_world"), std::string::npos);
  EXPECT_NE(message_of([&] { plain.with_transform(Mat3(1.0f), -1.0f); }).find("scale: expected a finite"),
            std::string::npos);
  EXPECT_NE(message_of([&] { plain.with_transform(Mat3(1.0f), std::nanf("")); }).find("scale"),
            std::string::npos);
}

}  // namespace
}  // namespace envmap
