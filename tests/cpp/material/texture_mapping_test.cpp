// Surface texture mappings: values at known points (axes, poles, equator, box corners), the
// seam and its wrap, and orientation properties stated geometrically (u grows counter-clockwise
// about +z; every cubic face seen from outside has right x up = its outward normal).
#include "envmap/material/texture_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "envmap/core/error.h"

namespace envmap {
namespace {

// float atan2 and a division: a few ulps of values in [0, 1].
constexpr float kTol = 1e-6f;

Vec3 on_circle(double theta, float z = 0.0f) { return {float(std::cos(theta)), float(std::sin(theta)), z}; }

TEST(CylindricalUv, UIsTheAzimuthFractionAndVScalesWithZ) {
  const CylindricalMapping m{-2.0f, 4.0f};
  for (int k = 0; k < 16; ++k) {
    const Vec2 uv = cylindrical_uv(Vec3(3, 3, 1) * on_circle(2 * kPiD * k / 16, 1.0f), m);
    EXPECT_NEAR(uv.x, k / 16.0f, kTol) << "k " << k;
    EXPECT_NEAR(uv.y, (1.0f - -2.0f) / 4.0f, kTol);
  }
  for (float z : {-2.0f, -1.0f, 0.0f, 2.0f, 6.0f}) EXPECT_NEAR(cylindrical_uv({1, 1, z}, m).y, (z + 2.0f) / 4.0f, kTol);
  // The radius does not matter.
  EXPECT_NEAR(cylindrical_uv({0, 0.01f, 0}, m).x, 0.25f, kTol);
  EXPECT_NEAR(cylindrical_uv({0, 100.0f, 0}, m).x, 0.25f, kTol);
}

TEST(CylindricalUv, WrapsAtTheSeamIntoZeroToOne) {
  const CylindricalMapping m;
  EXPECT_EQ(cylindrical_uv({1, 0, 0}, m).x, 0.0f);
  EXPECT_NEAR(cylindrical_uv(on_circle(1e-3), m).x, 1e-3 / (2 * kPiD), kTol);
  EXPECT_NEAR(cylindrical_uv(on_circle(-1e-3), m).x, 1.0 - 1e-3 / (2 * kPiD), kTol);
  // Just below the seam, theta + 2 pi rounds to 2 pi in float: folded to 0, never 1.
  const float u = cylindrical_uv({1, -1e-9f, 0}, m).x;
  EXPECT_GE(u, 0.0f);
  EXPECT_LT(u, 1.0f);
  EXPECT_EQ(cylindrical_uv({-1, 0, 0}, m).x, 0.5f);
  EXPECT_EQ(cylindrical_uv({0, 0, 5}, m).x, 0.0f) << "on the axis theta = 0";
}

TEST(CylindricalUv, UGrowsCounterClockwiseSeenFromPlusZ) {
  const CylindricalMapping m;
  // (+z) x (position) is the counter-clockwise tangent; a small step along it increases u.
  for (int k = 1; k < 12; ++k) {
    const Vec3 p = on_circle(2 * kPiD * k / 12);
    const Vec3 step = 1e-3f * glm::cross(Vec3(0, 0, 1), p);
    EXPECT_GT(cylindrical_uv(p + step, m).x, cylindrical_uv(p, m).x) << "k " << k;
  }
}

TEST(SphericalUv, FullSpherePolesEquatorAndAxes) {
  EXPECT_NEAR(spherical_uv({0, 0, 2}).y, 0.0f, kTol);
  EXPECT_NEAR(spherical_uv({0, 0, -2}).y, 1.0f, kTol);
  EXPECT_EQ(spherical_uv({0, 0, 0}), Vec2(0.0f)) << "the origin is theta = phi = 0";
  const float third = float(std::acos(1.0 / std::sqrt(3.0)) / kPiD);
  EXPECT_NEAR(spherical_uv({1, 1, 1}).y, third, kTol);
  EXPECT_NEAR(spherical_uv({1, 1, 1}).x, 0.125f, kTol);
  for (int k = 0; k < 8; ++k) {
    const Vec2 uv = spherical_uv(5.0f * on_circle(2 * kPiD * k / 8));
    EXPECT_NEAR(uv.x, k / 8.0f, kTol) << "k " << k;
    EXPECT_NEAR(uv.y, 0.5f, kTol) << "equator, k " << k;
  }
  // Near a pole the polar angle is still accurate (acos would lose it): phi = atan(1e-4).
  EXPECT_NEAR(spherical_uv({1e-4f, 0, 1}).y, 1e-4 / kPiD, 1e-9);
}

TEST(SphericalUv, PartialRangeMapsItsCornersToTheUnitSquare) {
  // A band above the equator, a quarter turn straddling the seam.
  const SphericalMapping m{-0.25f * kPi, 0.25f * kPi, 0.25f * kPi, 0.5f * kPi};
  validate(m);
  const auto at = [](double theta, double phi) {
    return Vec3(float(std::sin(phi) * std::cos(theta)), float(std::sin(phi) * std::sin(theta)), float(std::cos(phi)));
  };
  const Vec2 lo = spherical_uv(at(-0.25 * kPiD, 0.25 * kPiD), m), hi = spherical_uv(at(0.25 * kPiD - 1e-6, 0.5 * kPiD), m);
  EXPECT_NEAR(lo.x, 0.0f, 1e-5f);
  EXPECT_NEAR(lo.y, 0.0f, 1e-5f);
  EXPECT_NEAR(hi.x, 1.0f, 1e-5f);
  EXPECT_NEAR(hi.y, 1.0f, 1e-5f);
  EXPECT_NEAR(spherical_uv(at(0.0, 0.375 * kPiD), m).x, 0.5f, 1e-5f) << "theta = 0 is mid-range";
  EXPECT_NEAR(spherical_uv(at(0.0, 0.375 * kPiD), m).y, 0.5f, 1e-5f);
  // Outside the range: theta' in [theta_min, theta_min + 2 pi), so theta = pi is u = (pi + pi/4) / (pi/2) = 2.5.
  EXPECT_NEAR(spherical_uv(at(kPiD, 0.375 * kPiD), m).x, 2.5f, 1e-5f);
  EXPECT_NEAR(spherical_uv({0, 0, -1}, m).y, 3.0f, 1e-5f) << "phi = pi";
}

TEST(CubicFace, PicksTheDominantAxisWithTiesToZThenY) {
  EXPECT_EQ(cubic_face({2, 1, -1}), 0);
  EXPECT_EQ(cubic_face({-2, 1, -1}), 1);
  EXPECT_EQ(cubic_face({0.1f, 3, -1}), 2);
  EXPECT_EQ(cubic_face({0.1f, -3, -1}), 3);
  EXPECT_EQ(cubic_face({0.1f, 0.2f, 0.3f}), 4);
  EXPECT_EQ(cubic_face({0.1f, 0.2f, -0.3f}), 5);
  EXPECT_EQ(cubic_face({1, 1, 1}), 4) << "three-way tie -> z";
  EXPECT_EQ(cubic_face({1, -1, 0}), 3) << "x-y tie -> y";
  EXPECT_EQ(cubic_face({-1, 0, -1}), 5) << "x-z tie -> z";
  EXPECT_EQ(cubic_face({0, 1, 1}), 4) << "y-z tie -> z";
  EXPECT_EQ(cubic_face({0, 0, 0}), 4) << "zero normal -> +Z";
}

TEST(CubicUv, EveryFaceSeenFromOutsideIsUnmirrored) {
  const CubicMapping m{{-1, -2, -3}, {1, 2, 3}};
  validate(m);
  const Vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const Vec3 centre(0.0f);
  for (int f = 0; f < 6; ++f) {
    const Vec3 n = normals[f];
    EXPECT_EQ(cubic_face(n), f);
    // Finite differences of (u, v) along x, y, z give the 3-D directions of increasing u and v.
    Vec3 du(0.0f), dv(0.0f);
    for (int k = 0; k < 3; ++k) {
      Vec3 step(0.0f);
      step[k] = 0.5f;
      const Vec2 d = cubic_uv(centre + step, n, m) - cubic_uv(centre, n, m);
      du[k] = d.x, dv[k] = d.y;
    }
    // u runs to the right and v up as seen from outside: right x up points at the viewer.
    const Vec3 out = glm::normalize(glm::cross(glm::normalize(du), glm::normalize(dv)));
    EXPECT_NEAR(glm::dot(out, n), 1.0f, kTol) << "face " << f;
    EXPECT_NEAR(glm::dot(du, n), 0.0f, kTol) << "u must not change along the normal, face " << f;
    EXPECT_NEAR(glm::dot(dv, n), 0.0f, kTol) << "v must not change along the normal, face " << f;
    // The centre of the box is the centre of every face.
    EXPECT_NEAR(cubic_uv(centre, n, m).x, 0.5f, kTol);
    EXPECT_NEAR(cubic_uv(centre, n, m).y, 0.5f, kTol);
  }
  // Side faces have v up the z axis; the box corners span [0, 1].
  EXPECT_EQ(cubic_uv({1, 2, 3}, {1, 0, 0}, m), Vec2(1, 1));
  EXPECT_EQ(cubic_uv({-1, -2, -3}, {0, -1, 0}, m), Vec2(0, 0));
  EXPECT_EQ(cubic_uv({1, -2, 3}, {0, 0, 1}, m), Vec2(1, 0));
  // A flat box (zero extent in z) maps that axis to 0.5.
  EXPECT_EQ(cubic_uv({1, 2, 7}, {1, 0, 0}, CubicMapping{{-1, -2, 7}, {1, 2, 7}}), Vec2(1, 0.5f));
}

TEST(TextureMapping, ValidateRejectsBadParameters) {
  EXPECT_THROW(validate(CylindricalMapping{0.0f, 0.0f}), InvalidArgument);
  EXPECT_THROW(validate(CylindricalMapping{NAN, 1.0f}), InvalidArgument);
  EXPECT_THROW(validate(SphericalMapping{1.0f, 1.0f, 0.0f, kPi}), InvalidArgument);
  EXPECT_THROW(validate(SphericalMapping{0.0f, 7.0f, 0.0f, kPi}), InvalidArgument) << "more than a turn";
  EXPECT_THROW(validate(SphericalMapping{0.0f, 1.0f, -0.1f, 1.0f}), InvalidArgument);
  EXPECT_THROW(validate(SphericalMapping{0.0f, 1.0f, 0.0f, 3.2f}), InvalidArgument);
  EXPECT_THROW(validate(CubicMapping{{0, 0, 0}, {1, -1, 1}}), InvalidArgument);
  EXPECT_THROW(validate(CubicMapping{{0, 0, INFINITY}, {1, 1, 1}}), InvalidArgument);
  EXPECT_NO_THROW(validate(CylindricalMapping{}));
  EXPECT_NO_THROW(validate(SphericalMapping{}));
  EXPECT_NO_THROW(validate(CubicMapping{}));
  try {
    validate(CylindricalMapping{0.0f, -2.0f});
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("height = -2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace envmap
