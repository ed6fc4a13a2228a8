// Flat-projection maps: which part of the image each direction reads.
#include <gtest/gtest.h>

#include <cstddef>
#include <memory>

#include "envmap/core/error.h"
#include "envmap/environment/flat_map.h"

namespace envmap {
namespace {

// A 1-channel image holding `left` in its left half and `right` in its right half.
Image halves(int width, int height, float left, float right) {
  Image image(width, height, 1);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) image.pixel(i, j)[0] = i < width / 2 ? left : right;
  return image;
}

TEST(FlatMap, DualFisheyeReadsTheFrontLensLeftAndTheBackLensRight) {
  const DualFisheyeMap map(halves(32, 16, 1.0f, 2.0f), kPi * 190.0f / 180.0f);
  EXPECT_EQ(map.layout(), Layout::DualFisheye);
  EXPECT_EQ(map.sample(Vec3(0.3f, 0.2f, 1.0f), Filter::Nearest).r, 1.0f);
  EXPECT_EQ(map.sample(Vec3(0.3f, 0.2f, -1.0f), Filter::Nearest).r, 2.0f);
  EXPECT_FLOAT_EQ(map.texel_angle(), kPi * 190.0f / 180.0f / 16.0f);
}

TEST(FlatMap, FisheyeRightIsMinusXAndTheBackMirrors) {
  const FisheyeMap map(halves(16, 16, 1.0f, 2.0f), kPi);
  EXPECT_EQ(map.sample(Vec3(-0.5f, 0.0f, 1.0f), Filter::Nearest).r, 2.0f);  // right half
  EXPECT_EQ(map.sample(Vec3(0.5f, 0.0f, 1.0f), Filter::Nearest).r, 1.0f);
  EXPECT_EQ(map.sample(Vec3(-0.5f, 0.0f, -1.0f), Filter::Nearest).r, 2.0f);  // mirrored
}

TEST(FlatMap, AngularRightIsPlusX) {
  const AngularMap map(halves(16, 16, 1.0f, 2.0f));
  EXPECT_EQ(map.sample(Vec3(0.5f, 0.0f, 1.0f), Filter::Nearest).r, 2.0f);
  EXPECT_EQ(map.sample(Vec3(0.5f, 0.0f, -1.0f), Filter::Nearest).r, 2.0f);
  EXPECT_EQ(map.sample(Vec3(-0.5f, 0.0f, -1.0f), Filter::Nearest).r, 1.0f);
  EXPECT_FLOAT_EQ(map.texel_angle(), 2.0f * kPi / 16.0f);
}

TEST(FlatMap, ShapesAndFieldsOfViewAreChecked) {
  EXPECT_THROW(DualFisheyeMap(Image(16, 16, 1), kPi), InvalidArgument);
  EXPECT_THROW(AngularMap(Image(32, 16, 1)), InvalidArgument);
  EXPECT_THROW(FisheyeMap(Image(16, 16, 1), 0.0f), InvalidArgument);
  const auto made = make_flat_map(Image(8, 8, 1), FlatProjection{Layout::Fisheye, 2.0f, Mat3(1.0f)});
  ASSERT_NE(dynamic_cast<const FisheyeMap*>(made.get()), nullptr);
  EXPECT_FLOAT_EQ(static_cast<const FisheyeMap&>(*made).fov(), 2.0f);
}

}  // namespace
}  // namespace envmap
