// Physics of optics.h, checked against closed forms the code does not use: angles measured
// with cross/dot products, Snell's law in sines, the Fresnel equations in their sine/tangent
// (textbook) form, Brewster's angle and the critical angle asin(n2/n1).
#include "envmap/material/optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <random>
#include <string>
#include <utility>

#include "envmap/core/error.h"

#include "reference/optics_reference.h"

namespace envmap {
namespace {

// A unit vector uniform on the sphere.
DVec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  DVec3 v;
  do v = {g(rng), g(rng), g(rng)};
  while (glm::length(v) < 1e-6);
  return glm::normalize(v);
}

// An incident direction and a normal with dot(n, i) < 0 (the documented convention).
void random_pair(std::mt19937_64& rng, DVec3& i, DVec3& n) {
  i = random_unit(rng);
  n = random_unit(rng);
  if (glm::dot(n, i) > 0) n = -n;
}

// The incident direction at angle theta to -n, in the x-y plane, for n = +y.
DVec3 incident_at(double theta) { return {std::sin(theta), -std::cos(theta), 0.0}; }

using reference::textbook_fresnel;

constexpr int kSamples = 20000;
constexpr double kPiHalf = 0.5 * kPiD;

// Rounding in a few double operations on unit vectors: well above 1e-16, far below any real error.
constexpr double kTightD = 1e-12;

TEST(Reflect, IsUnitWithEqualAnglesInThePlaneOfIncidence) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < kSamples; ++k) {
    DVec3 i, n;
    random_pair(rng, i, n);
    const DVec3 r = reflect(i, n);
    ASSERT_NEAR(glm::length(r), 1.0, kTightD) << "sample " << k;
    // Angle of incidence (between -i and n) equals the angle of reflection (between r and n).
    ASSERT_NEAR(glm::dot(r, n), glm::dot(-i, n), kTightD) << "sample " << k;
    // r lies in the plane spanned by i and n.
    ASSERT_NEAR(glm::dot(r, glm::normalize(glm::cross(i, n))), 0.0, 1e-9) << "sample " << k;
    // The tangential component is unchanged.
    const DVec3 ti = i - glm::dot(i, n) * n, tr = r - glm::dot(r, n) * n;
    ASSERT_NEAR(glm::length(ti - tr), 0.0, kTightD) << "sample " << k;
  }
}

TEST(Reflect, FloatPathAgreesWithDouble) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 1000; ++k) {
    DVec3 i, n;
    random_pair(rng, i, n);
    const DVec3 rd = reflect(i, n);
    const Vec3 rf = reflect(Vec3(i), Vec3(n));
    // float has 6e-8 relative precision; three roundings per component.
    ASSERT_NEAR(glm::length(DVec3(rf) - rd), 0.0, 1e-6) << "sample " << k;
  }
}

TEST(Refract, ObeysSnellsLawAndStaysInThePlane) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> index(1.0, 2.5);
  int transmitted = 0;
  for (int k = 0; k < kSamples; ++k) {
    DVec3 i, n;
    random_pair(rng, i, n);
    const double n1 = index(rng), n2 = index(rng);
    const Refraction<double> t = refract(i, n, n1 / n2);
    const double sin_i = glm::length(glm::cross(i, n));
    if (t.tir) {
      ASSERT_GT(n1 * sin_i, n2) << "TIR below the critical angle, sample " << k;
      ASSERT_EQ(t.direction, DVec3(0.0)) << "sample " << k;
      continue;
    }
    ++transmitted;
    const double sin_t = glm::length(glm::cross(t.direction, n));
    ASSERT_NEAR(glm::length(t.direction), 1.0, kTightD) << "sample " << k;
    ASSERT_NEAR(n1 * sin_i, n2 * sin_t, 1e-9) << "sample " << k << " n1 " << n1 << " n2 " << n2;
    ASSERT_LT(glm::dot(t.direction, n), 0.0) << "t must cross to the far side, sample " << k;
    ASSERT_NEAR(glm::dot(t.direction, glm::normalize(glm::cross(i, n))), 0.0, 1e-9) << "sample " << k;
  }
  EXPECT_GT(transmitted, kSamples / 2);
}

TEST(Refract, TotalInternalReflectionBeginsExactlyAtTheCriticalAngle) {
  for (double n1 : {1.3333, 1.5, 2.417}) {
    const double n2 = 1.0, critical = std::asin(n2 / n1);
    const DVec3 n(0, 1, 0);
    // 1e-9 rad moves sin^2(theta_t) by ~1e-9, far above double rounding (~1e-16).
    const Refraction<double> below = refract(incident_at(critical - 1e-9), n, n1 / n2);
    const Refraction<double> above = refract(incident_at(critical + 1e-9), n, n1 / n2);
    EXPECT_FALSE(below.tir) << "n1 " << n1;
    EXPECT_NEAR(glm::length(below.direction), 1.0, 1e-12) << "n1 " << n1;
    EXPECT_NEAR(below.direction.y, 0.0, 1e-4) << "just below the critical angle t grazes the surface";
    EXPECT_TRUE(above.tir) << "n1 " << n1;
    EXPECT_EQ(above.direction, DVec3(0.0));
    // Float: margins of 1e-3 rad, above float rounding of sin^2 (~1e-7).
    EXPECT_FALSE(refract(Vec3(incident_at(critical - 1e-3)), Vec3(n), float(n1 / n2)).tir);
    EXPECT_TRUE(refract(Vec3(incident_at(critical + 1e-3)), Vec3(n), float(n1 / n2)).tir);
  }
}

TEST(Refract, NormalIncidenceGoesStraightThrough) {
  const Refraction<double> t = refract(DVec3(0, -1, 0), DVec3(0, 1, 0), 1.0 / 1.5);
  EXPECT_FALSE(t.tir);
  EXPECT_NEAR(glm::length(t.direction - DVec3(0, -1, 0)), 0.0, 1e-15);
}

TEST(Fresnel, NormalIncidenceIsR0AndGrazingIsOne) {
  for (double n2 : {1.0003, 1.3333, 1.5, 2.417}) {
    for (auto [a, b] : {std::pair{1.0, n2}, std::pair{n2, 1.0}}) {
      const double r0 = std::pow((a - b) / (a + b), 2);
      EXPECT_NEAR(fresnel(1.0, a, b), r0, 1e-15) << a << " -> " << b;
      EXPECT_NEAR(schlick(1.0, a, b), r0, 1e-15) << a << " -> " << b;
      EXPECT_DOUBLE_EQ(fresnel(0.0, a, b), 1.0) << a << " -> " << b;
      EXPECT_DOUBLE_EQ(schlick(0.0, a, b), 1.0) << a << " -> " << b;
    }
  }
  EXPECT_EQ(fresnel(0.3, 1.5, 1.5), 0.0) << "equal indices: no interface";
}

TEST(Fresnel, MatchesTheTextbookSineTangentForm) {
  for (auto [n1, n2] : {std::pair{1.0, 1.5}, std::pair{1.5, 1.0}, std::pair{1.0, 2.417}, std::pair{1.3333, 1.0}}) {
    for (int k = 1; k < 2000; ++k) {
      const double theta = kPiHalf * k / 2000.0;
      // Both forms are exact; they differ by rounding, amplified near grazing and critical angles.
      ASSERT_NEAR(fresnel(std::cos(theta), n1, n2), textbook_fresnel(theta, n1, n2), 1e-9)
          << n1 << " -> " << n2 << " theta " << theta;
    }
  }
}

TEST(Fresnel, BrewsterAngleCancelsThePPolarisation) {
  // At tan(theta_B) = n2/n1, Rp = 0 and theta_i + theta_t = 90 deg, so R = Rs/2 = cos^2(2 theta_B)/2.
  for (auto [n1, n2] : {std::pair{1.0, 1.5}, std::pair{1.5, 1.0}, std::pair{1.0, 2.417}}) {
    const double brewster = std::atan(n2 / n1);
    EXPECT_NEAR(fresnel(std::cos(brewster), n1, n2), 0.5 * std::pow(std::cos(2 * brewster), 2), 1e-14);
  }
}

TEST(Fresnel, ReachesOneContinuouslyAtTheCriticalAngle) {
  for (double n1 : {1.3333, 1.5, 2.417}) {
    const double critical = std::asin(1.0 / n1);
    double previous = 0.0;
    // 1 - R ~ sqrt(critical - theta): it closes steadily as theta approaches the critical angle.
    for (double gap : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10}) {
      const double r = fresnel(std::cos(critical - gap), n1, 1.0);
      EXPECT_GT(r, previous) << "n1 " << n1 << " gap " << gap;
      EXPECT_LT(1.0 - r, 30.0 * std::sqrt(gap)) << "n1 " << n1 << " gap " << gap;
      previous = r;
    }
    EXPECT_EQ(fresnel(std::cos(critical + 1e-10), n1, 1.0), 1.0);
  }
}

TEST(Schlick, StaysWithinItsKnownErrorOfTheExactCurve) {
  // Largest |schlick - fresnel| over theta in [0, 90 deg] measured at 1e5 angles (the same for
  // n1 -> n2 and n2 -> n1 with cos_t used when leaving the denser side): 0.0357 for glass,
  // 0.0591 for water, 0.0754 for diamond. The bounds leave 1e-3 over those figures.
  struct Case {
    double n, bound;
  };
  for (Case c : {Case{1.5, 0.0367}, Case{1.3333, 0.0601}, Case{2.417, 0.0764}}) {
    for (auto [n1, n2] : {std::pair{1.0, c.n}, std::pair{c.n, 1.0}}) {
      double worst = 0.0;
      for (int k = 0; k <= 100000; ++k) {
        const double cos_i = k / 100000.0;
        worst = std::max(worst, std::abs(schlick(cos_i, n1, n2) - fresnel(cos_i, n1, n2)));
      }
      EXPECT_LT(worst, c.bound) << n1 << " -> " << n2;
      EXPECT_GT(worst, c.bound - 2e-3) << "the bound should be tight: " << n1 << " -> " << n2;
    }
  }
}

TEST(IorPresets, AreTheReportsTable) {
  const std::pair<const char*, double> expected[] = {{"vacuum", 1.0}, {"air", 1.0003}, {"water", 1.3333},
                                                     {"glass", 1.5},  {"plastic", 1.5}, {"diamond", 2.417}};
  ASSERT_EQ(std::size(kIorPresets), std::size(expected));
  for (std::size_t k = 0; k < std::size(expected); ++k) {
    EXPECT_EQ(std::string(kIorPresets[k].name), expected[k].first);
    EXPECT_EQ(kIorPresets[k].value, expected[k].second);
    EXPECT_EQ(ior_preset(expected[k].first), expected[k].second);
  }
  try {
    ior_preset("unobtainium");
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("unobtainium"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("diamond"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace envmap
