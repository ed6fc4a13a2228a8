// The angular and fisheye conventions of mapping.h: closed-form points and round trips.
#include "envmap/environment/mapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace envmap {
namespace {

constexpr double kPiD = 3.14159265358979323846;

void expect_near(const DVec3& a, const DVec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Mapping, AngularMapCentreIsPlusZRimIsMinusZRightIsPlusX) {
  EXPECT_EQ(angular_st(DVec3(0, 0, 1)), DVec2(0.5, 0.5));
  // 90 degrees from +z lands half way to the rim: r = (pi/2)/pi.
  const DVec2 px = angular_st(DVec3(1, 0, 0)), py = angular_st(DVec3(0, 1, 0));
  EXPECT_NEAR(px.x, 0.75, 1e-15);
  EXPECT_NEAR(px.y, 0.5, 1e-15);
  EXPECT_NEAR(py.x, 0.5, 1e-15);
  EXPECT_NEAR(py.y, 0.75, 1e-15);  // t up: the upper half of the photo
  expect_near(angular_dir(DVec2(1.0 - 1e-12, 0.5)), DVec3(0, 0, -1), 1e-5);
  expect_near(angular_dir(DVec2(0.5, 0.5)), DVec3(0, 0, 1), 0.0);
}

TEST(Mapping, AngularMapRoundTripsEverywhereInTheDisk) {
  for (double s = 0.01; s < 1.0; s += 0.049) {
    for (double t = 0.01; t < 1.0; t += 0.049) {
      const DVec2 st(s, t);
      if (glm::length(2.0 * st - 1.0) >= 0.999) continue;
      const DVec3 d = angular_dir(st);
      EXPECT_NEAR(glm::length(d), 1.0, 1e-12);
      const DVec2 back = angular_st(d);
      EXPECT_NEAR(back.x, s, 1e-12);
      EXPECT_NEAR(back.y, t, 1e-12);
    }
  }
}

TEST(Mapping, FisheyeIsEquidistantAboutItsAxis) {
  const double fov = kPiD;  // 180 degrees: r = theta / (pi/2)
  EXPECT_EQ(fisheye_st(DVec3(0, 0, 1), fov), DVec2(0.5, 0.5));
  // Seen from inside looking along +z, +x is on the left: 90 degrees away is the circle's edge.
  const DVec2 px = fisheye_st(DVec3(1, 0, 0), fov);
  EXPECT_NEAR(px.x, 0.0, 1e-15);
  EXPECT_NEAR(px.y, 0.5, 1e-15);
  // 45 degrees up: half way to the top edge.
  const DVec2 up = fisheye_st(DVec3(0, std::sqrt(0.5), std::sqrt(0.5)), fov);
  EXPECT_NEAR(up.x, 0.5, 1e-15);
  EXPECT_NEAR(up.y, 0.75, 1e-15);
  // The back lens looks along -z with +x on its right.
  const DVec2 back = fisheye_st(DVec3(1, 0, -1), fov, false);
  EXPECT_NEAR(back.x, 0.75, 1e-15);
  // A 200-degree lens puts 90 degrees at r = 90/100.
  EXPECT_NEAR(fisheye_st(DVec3(0, 1, 0), 200.0 * kPiD / 180.0).y, 0.5 + 0.5 * 0.9, 1e-15);
}

TEST(Mapping, FisheyeRoundTripsForBothLensesAndWideFields) {
  for (double fov : {kPiD, 200.0 * kPiD / 180.0}) {
    for (bool front : {true, false}) {
      for (double s = 0.02; s < 1.0; s += 0.06) {
        for (double t = 0.02; t < 1.0; t += 0.06) {
          const DVec2 st(s, t);
          if (glm::length(2.0 * st - 1.0) >= 0.999) continue;
          const DVec2 back = fisheye_st(fisheye_dir(st, fov, front), fov, front);
          EXPECT_NEAR(back.x, s, 1e-12) << fov << " " << front;
          EXPECT_NEAR(back.y, t, 1e-12) << fov << " " << front;
        }
      }
    }
  }
}

}  // namespace
}  // namespace envmap
