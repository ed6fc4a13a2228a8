// Probe capture against the map conversion it must reproduce when nothing is local, and against
// the closed-form shading of the walls of a room.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "envmap/core/error.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/mapping.h"
#include "envmap/probe/capture.h"

namespace envmap {
namespace {

std::shared_ptr<const EnvironmentMap> sky(int width) {
  return std::make_shared<LatLongMap>(builtin_environment("sky", width));
}

RenderOptions trilinear() {
  RenderOptions options;
  options.filter = Filter::Trilinear;
  return options;
}

TEST(Capture, WithNothingLocalEqualsToCube) {
  // A source coarser than the capture everywhere (lat-long texel angles (2 pi/32 pi/16 sin
  // theta)^(1/2) >= 0.061 even at the poles, capture texels <= 2/32), so to_cube reads one
  // trilinear sub-texel per texel at the texel's own angular size -- which is what capture's
  // primary ray cone is. Same direction, same lookup: equal up to the rounding of two
  // computations of the same direction (1e-5 relative).
  const auto env = sky(32);
  const int n = 32;
  const auto reference = to_cube(*env, n);
  Scene empty(env);
  Scene excluded(env);  // objects are invisible to the probe
  excluded.add_sphere({0.1f, 0, 0}, 0.5f, Mirror{});
  excluded.add_teapot(3, Diffuse{});
  for (const Scene* scene : {&empty, &excluded}) {
    const auto cube = capture(*scene, {0.1f, 0.2f, -0.3f}, n, true, trilinear());
    ASSERT_EQ(cube->size(), n);
    ASSERT_EQ(cube->channels(), 3);
    double worst = 0.0;
    for (int k = 0; k < 6 * n * n * 3; ++k) {
      const double a = cube->data()[k], b = reference->data()[k];
      worst = std::max(worst, std::abs(a - b) / (1.0 + std::abs(b)));
    }
    EXPECT_LT(worst, 1e-5) << "largest relative difference from to_cube";
  }
}

// A room [-2, 2] x [-1, 3] x [-3, 1] of Diffuse walls lit by a light inside, seen from (0, 1, -1):
// the texel at each face centre looks straight at a wall, whose shading is, in closed form,
// color * (ambient + diffuse * max(n . l, 0)) with n the wall's inward normal. The point light's
// equation alone: a black map and max_depth 1 (Diffuse is lit by the map too, and inter-reflects).
TEST(Capture, RoomFaceCentresShowTheLitWallsThere) {
  const Vec3 lo(-2, -1, -3), hi(2, 3, 1), at(0, 1, -1);
  const Color wall(0.7f, 0.5f, 0.3f);
  Scene scene(std::make_shared<LatLongMap>(Image(16, 8, 3)));
  scene.add_box(lo, hi, Diffuse{wall}, Role::Environment);
  scene.add_sphere(at, 0.5f, Mirror{});  // an object at the probe: excluded
  Light light;
  light.position = {1.0f, 2.5f, 0.5f};
  light.ambient = Color(0.1f, 0.2f, 0.15f);
  light.diffuse = Color(0.9f, 0.8f, 1.0f);
  scene.set_light(light);
  const int n = 9;  // odd: the centre texel's direction is the face axis exactly
  RenderOptions one_interaction;
  one_interaction.max_depth = 1;
  const auto cube = capture(scene, at, n, true, one_interaction);
  for (int face = 0; face < 6; ++face) {
    const DVec3 axis = glm::normalize(DVec3(cube_point(face, DVec2(0.5, 0.5))));
    // Where the axis from `at` meets the wall.
    double t = 1e30;
    for (int a = 0; a < 3; ++a) {
      if (axis[a] != 0) t = std::min(t, ((axis[a] > 0 ? hi[a] : lo[a]) - at[a]) / axis[a]);
    }
    const DVec3 p = DVec3(at) + t * axis, normal = -axis;
    const DVec3 l = glm::normalize(DVec3(light.position) - p);
    const double lambert = std::max(glm::dot(normal, l), 0.0);
    const float* texel = cube->data() + ((std::size_t(face) * n + n / 2) * n + n / 2) * 3;
    for (int k = 0; k < 3; ++k) {
      const double expected = wall[k] * (light.ambient[k] + light.diffuse[k] * lambert);
      // Float shading of one point: 1e-5.
      EXPECT_NEAR(texel[k], expected, 1e-5) << "face " << kCubeFaceNames[face] << " channel " << k;
    }
  }
}

TEST(Capture, EmissiveWallsWithAnObjectVisible) {
  // With exclude_objects = false the mirror sphere between the probe and the +X wall is seen:
  // its centre texel reflects straight back, into the -X wall behind the probe.
  Scene scene(sky(64));
  scene.add_box({-3, -3, -3}, {3, 3, 3}, Emissive{Color(0.25f, 0.5f, 0.75f)}, Role::Environment);
  scene.add_sphere({1.5f, 0, 0}, 0.5f, Mirror{Color(0.5f)});
  const auto seen = capture(scene, {0, 0, 0}, 5, false, RenderOptions());
  const auto hidden = capture(scene, {0, 0, 0}, 5, true, RenderOptions());
  const float* s = seen->data() + (std::size_t(kPosX) * 25 + 12) * 3;
  const float* h = hidden->data() + (std::size_t(kPosX) * 25 + 12) * 3;
  const float emitted[3] = {0.25f, 0.5f, 0.75f};
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(h[k], emitted[k]);
    EXPECT_FLOAT_EQ(s[k], 0.5f * emitted[k]);
  }
}

TEST(Capture, BitIdenticalForOneAndTwoThreads) {
  Scene scene(sky(64));
  scene.add_box({-3, -1, -3}, {3, 3, 3}, Diffuse{}, Role::Environment);
  scene.add_sphere({1, 0, 0}, 0.5f, Glass{});
  RenderOptions options;
  options.spp = 2;
  options.threads = 1;
  const auto a = capture(scene, {0, 0.5f, 0}, 12, false, options);
  options.threads = 2;
  const auto b = capture(scene, {0, 0.5f, 0}, 12, false, options);
  for (int k = 0; k < 6 * 12 * 12 * 3; ++k) ASSERT_EQ(a->data()[k], b->data()[k]) << k;
}

TEST(Capture, RejectsBadArguments) {
  Scene scene(sky(64));
  auto expect_message = [&](const Vec3& at, int size, const RenderOptions& options, const char* field) {
    try {
      capture(scene, at, size, true, options);
      FAIL() << "accepted " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_message({std::nanf(""), 0, 0}, 4, {}, "at");
  expect_message({0, 0, 0}, 0, {}, "size");
  expect_message({0, 0, 0}, kMaxCaptureSize + 1, {}, "size");
  RenderOptions options;
  options.max_depth = 65;
  expect_message({0, 0, 0}, 4, options, "max_depth");
}

}  // namespace
}  // namespace envmap
