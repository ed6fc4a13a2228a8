// proxy_fit.h: the texel solid angles sum to the sphere, and a box room seen from inside fits
// itself on the sides the rays meet head-on.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/probe/proxy_fit.h"

namespace envmap {
namespace {

TEST(ProxyFit, TexelSolidAnglesSumToTheSphere) {
  for (int size : {1, 3, 64}) {
    double sum = 0.0;
    for (int j = 0; j < size; ++j) {
      for (int i = 0; i < size; ++i) sum += cube_texel_solid_angle(size, i, j);
    }
    EXPECT_NEAR(6.0 * sum, 4.0 * kPiD, 1e-12) << size;
  }
  // One texel of a 1 x 1 face: a sixth of the sphere.
  EXPECT_NEAR(cube_texel_solid_angle(1, 0, 0), 4.0 * kPiD / 6.0, 1e-12);
}

TEST(ProxyFit, BoxRoomWithoutCeiling) {
  Image image(8, 4, 3);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 8; ++i) image.set_rgb(i, j, Color(1.0f));
  }
  Scene scene(std::make_shared<LatLongMap>(std::move(image)));
  // An Emissive, converted at each call: copying a Material here trips GCC 12's
  // -Wmaybe-uninitialized (a false positive in the variant's copy under ASan).
  const Emissive wall{Color(1.0f)};
  // Floor and four walls of [-1, 1]^3, 0.1 thick outside it; no ceiling.
  scene.add_box(Vec3(-1.0f, -1.1f, -1.0f), Vec3(1.0f, -1.0f, 1.0f), wall, Role::Environment);
  scene.add_box(Vec3(-1.1f, -1.0f, -1.0f), Vec3(-1.0f, 1.0f, 1.0f), wall, Role::Environment);
  scene.add_box(Vec3(1.0f, -1.0f, -1.0f), Vec3(1.1f, 1.0f, 1.0f), wall, Role::Environment);
  scene.add_box(Vec3(-1.0f, -1.0f, -1.1f), Vec3(1.0f, 1.0f, -1.0f), wall, Role::Environment);
  scene.add_box(Vec3(-1.0f, -1.0f, 1.0f), Vec3(1.0f, 1.0f, 1.1f), wall, Role::Environment);
  const BoxProxyFit fit = fit_box_proxy(scene, Vec3(0.0f), 32, 1);
  // The opening is the +Y face seen from the centre: exactly a sixth, texel for texel.
  EXPECT_NEAR(fit.open_fraction, 1.0 / 6.0, 1e-9);
  EXPECT_NEAR(fit.box.min.x, -1.0f, 1e-5f);
  EXPECT_NEAR(fit.box.max.x, 1.0f, 1e-5f);
  EXPECT_NEAR(fit.box.min.y, -1.0f, 1e-5f);
  EXPECT_LT(fit.box.max.y, 1.0f);  // the walls' top edges, a texel's footprint below
  EXPECT_GT(fit.box.max.y, 1.0f - 2.0f * std::sqrt(3.0f) * 2.0f / 32.0f);
  // The same for any thread count.
  const BoxProxyFit again = fit_box_proxy(scene, Vec3(0.0f), 32, 0);
  EXPECT_EQ(again.open_fraction, fit.open_fraction);
  EXPECT_EQ(again.box.max, fit.box.max);
  EXPECT_THROW(fit_box_proxy(scene, Vec3(0.0f), 0), InvalidArgument);
}

TEST(ProxyFit, NoBoxFromAFloorAlone) {
  Image image(8, 4, 3);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 8; ++i) image.set_rgb(i, j, Color(1.0f));
  }
  Scene scene(std::make_shared<LatLongMap>(std::move(image)));
  scene.add_box(Vec3(-1.0f, -1.1f, -1.0f), Vec3(1.0f, -1.0f, 1.0f), Emissive{Color(1.0f)}, Role::Environment);
  EXPECT_THROW(fit_box_proxy(scene, Vec3(0.0f), 8), InvalidArgument);  // flat along y
}

}  // namespace
}  // namespace envmap
