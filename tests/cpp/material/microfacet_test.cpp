// GGX microfacets and the rough BSDFs: the distribution's normalisations by quadrature,
// chi-square goodness of fit of the samplers against their stated densities (as Mitsuba's
// chi2 tests: histogram of samples vs the density integrated over each bin), sample weights
// against f |cos| / pdf, and the conductor Fresnel against the dielectric one.
#include "envmap/material/microfacet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "envmap/core/rng.h"
#include "envmap/material/optics.h"
#include "envmap/material/rough_bsdf.h"
#include "tests_chi2.h"

namespace envmap {
namespace {

Vec3 view_at(float theta_degrees) {
  const float t = theta_degrees * kPi / 180.0f;
  return {std::sin(t), 0.0f, std::cos(t)};
}

TEST(Microfacet, DistributionAndVisibleNormalsAreNormalised) {
  for (const float alpha : {0.1f, 0.3f, 0.7f, 1.0f}) {
    // The projected area of the microsurface is 1: int D(m) m.z dm = 1.
    const double projected = integrate_sphere(
        [&](const Vec3& m) { return double(ggx_d(m, alpha)) * std::max(0.0f, m.z); }, 2048, 256);
    EXPECT_NEAR(projected, 1.0, 2e-3) << alpha;
    for (const float theta : {0.0f, 45.0f, 80.0f}) {  // Smith's G1 makes D_o a density
      const Vec3 o = view_at(theta);
      const double visible =
          integrate_sphere([&](const Vec3& m) { return double(ggx_visible_pdf(o, m, alpha)); }, 2048, 256);
      EXPECT_NEAR(visible, 1.0, 3e-3) << alpha << " " << theta;
    }
  }
}

RoughBsdf conductor(float alpha) {
  RoughBsdf b;
  b.kind = BsdfKind::RoughConductor;
  b.alpha = alpha;
  return b;
}

RoughBsdf dielectric(float alpha, float eta) {
  RoughBsdf b;
  b.kind = BsdfKind::RoughDielectric;
  b.alpha = alpha;
  b.eta = eta;
  return b;
}

// Chi-square of sample() against evaluate().pdf over the sphere of directions, and every
// sample's weight against value / pdf.
void expect_sampler_fits(const RoughBsdf& b, const Vec3& wo, const char* what) {
  constexpr int kSamples = 200000;
  std::vector<Vec3> samples;
  samples.reserve(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const SampleKey key{11, std::uint32_t(k), 0};
    BsdfSample s;
    if (!sample(b, wo, uniform_float(key, 0, 1), uniform_float(key, 0, 2), uniform_float(key, 0, 3), s)) continue;
    samples.push_back(s.direction);
    if (k % 97 == 0) {
      const BsdfValue v = evaluate(b, wo, s.direction);
      ASSERT_GT(v.pdf, 0.0f) << what;
      EXPECT_NEAR(v.pdf / s.pdf, 1.0f, 2e-3f) << what;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c], v.value[c] / v.pdf, 2e-3f * (1.0f + s.weight[c])) << what;
    }
  }
  const Chi2Result r = chi2_sphere(
      samples, kSamples, [&](const Vec3& wi) { return double(evaluate(b, wo, wi).pdf); }, 40, 80, 24);
  EXPECT_LT(r.z, kChi2RejectZ) << what << ": chi2 " << r.chi2 << " dof " << r.dof;
}

TEST(Microfacet, VisibleNormalSamplingFitsChiSquare) {
  for (const float alpha : {0.05f, 0.1f, 0.3f, 0.6f, 1.0f}) {
    for (const float theta : {0.0f, 30.0f, 60.0f, 85.0f}) {
      const std::string what = "conductor alpha " + std::to_string(alpha) + " theta " + std::to_string(theta);
      expect_sampler_fits(conductor(alpha), view_at(theta), what.c_str());
    }
  }
}

TEST(Microfacet, RoughDielectricReflectionAndTransmissionFitChiSquare) {
  for (const float eta : {1.5f, 1.0f / 1.5f}) {
    for (const float alpha : {0.1f, 0.4f}) {
      for (const float theta : {10.0f, 50.0f, 75.0f}) {
        const std::string what = "dielectric eta " + std::to_string(eta) + " alpha " + std::to_string(alpha) +
                                 " theta " + std::to_string(theta);
        expect_sampler_fits(dielectric(alpha, eta), view_at(theta), what.c_str());
      }
    }
  }
}

TEST(Microfacet, LambertSamplingFitsChiSquare) {
  RoughBsdf b;
  b.tint = Color(0.5f);
  expect_sampler_fits(b, view_at(40.0f), "lambert");
}

// A sampler that does not follow its density must fail the same test.
TEST(Microfacet, ChiSquareRejectsAWrongDensity) {
  const RoughBsdf b = conductor(0.3f);
  const Vec3 wo = view_at(30.0f);
  constexpr int kSamples = 200000;
  std::vector<Vec3> samples;
  for (int k = 0; k < kSamples; ++k) {
    const SampleKey key{11, std::uint32_t(k), 0};
    BsdfSample s;
    if (sample(b, wo, uniform_float(key, 0, 1), uniform_float(key, 0, 2), 0.0f, s)) samples.push_back(s.direction);
  }
  const RoughBsdf wrong = conductor(0.33f);
  const Chi2Result r =
      chi2_sphere(samples, kSamples, [&](const Vec3& wi) { return double(evaluate(wrong, wo, wi).pdf); });
  EXPECT_GT(r.z, kChi2RejectZ);
}

TEST(Microfacet, ConductorFresnelIsTheDielectricOneForZeroK) {
  for (const float eta : {1.2f, 1.5f, 2.4f}) {
    for (float c = 0.05f; c <= 1.0f; c += 0.05f) EXPECT_NEAR(fresnel_conductor(c, eta, 0.0f), fresnel(c, 1.0f, eta), 1e-5f);
  }
  // Gold at 650 nm-ish (eta 0.18, k 3.4): normal incidence ((n-1)^2 + k^2) / ((n+1)^2 + k^2).
  const float n = 0.18f, k = 3.4f;
  EXPECT_NEAR(fresnel_conductor(1.0f, n, k), ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k), 1e-5f);
  EXPECT_NEAR(fresnel_conductor(0.0f, n, k), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace envmap
