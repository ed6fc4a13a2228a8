// Rough materials in the ray tracer against quadratures written here (double precision, from the
// formulas of Walter et al. 2007 / Heitz 2014, not from microfacet.h): the white furnace equals
// the single-scattering GGX albedo, a bright texel's lobe matches the quadrature of f cos over it,
// the BSDF-only, environment-only and MIS estimators agree, and alpha -> 0 is Mirror / Glass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "envmap/core/rng.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/importance.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/render/raytrace_renderer.h"
#include "envmap/render/render.h"
#include "envmap/render/rough_sampling.h"

namespace envmap {
namespace {

// GGX f cos for a conductor with F = 1 at view o = +z, direction (theta, phi) of i, in double.
double ggx_f_cos_normal_view(double alpha, double cos_i) {
  if (cos_i <= 0.0) return 0.0;
  const double a2 = alpha * alpha;
  const double cos_h = std::sqrt((1.0 + cos_i) / 2.0);  // h bisects +z and i
  const double t = cos_h * cos_h * (a2 - 1.0) + 1.0;
  const double d = a2 / (kPiT<double> * t * t);
  const double tan2_i = (1.0 - cos_i * cos_i) / (cos_i * cos_i);
  const double lambda_i = 0.5 * (std::sqrt(1.0 + a2 * tan2_i) - 1.0);  // Lambda(o) = 0 at normal view
  return d / (1.0 + lambda_i) / 4.0;  // D G2 / (4 cos_o cos_i) * cos_i, cos_o = 1
}

// The albedo at normal incidence, int f cos d omega, by the midpoint rule in theta.
double ggx_albedo_normal(double alpha) {
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double theta = (k + 0.5) * (kPiT<double> / 2.0) / n;
    sum += ggx_f_cos_normal_view(alpha, std::cos(theta)) * std::sin(theta);
  }
  return sum * (kPiT<double> / 2.0) / n * 2.0 * kPiT<double>;
}

struct Estimate {
  double mean = 0.0, standard_error = 0.0;
};

// The mean of `n` traced rays along -z onto the top of a unit sphere at the origin (normal
// incidence), in 16 batches of independent seeds whose samples are stratified (core/rng.h's
// sobol_pair): the standard error is that of the 16 batch means.
Estimate trace_normal(const Scene& scene, const RenderOptions& options, int n, int channel = 0) {
  const RaytraceRenderer tracer(scene, options, 0.0f, false);
  Ray ray;
  ray.origin = {0.0f, 0.0f, 5.0f};
  ray.direction = {0.0f, 0.0f, -1.0f};
  constexpr int kBatches = 16;
  const int per_batch = std::max(1, n / kBatches);
  double sum = 0.0, sum2 = 0.0;
  for (int b = 0; b < kBatches; ++b) {
    double batch = 0.0;
    for (int k = 0; k < per_batch; ++k) {
      batch += tracer.trace(ray, 0.0f, SampleKey{std::uint32_t(b + 1), 0, std::uint32_t(k)}).color[channel];
    }
    batch /= per_batch;
    sum += batch;
    sum2 += batch * batch;
  }
  Estimate e;
  e.mean = sum / kBatches;
  e.standard_error = std::sqrt(std::max(0.0, sum2 / kBatches - e.mean * e.mean) / (kBatches - 1));
  return e;
}

RenderOptions options(Filter filter = Filter::Bilinear) {
  RenderOptions o;
  o.mode = Mode::Raytrace;
  o.filter = filter;
  o.max_depth = 8;
  return o;
}

TEST(RoughMirror, WhiteFurnaceIsTheSingleScatteringAlbedo) {
  for (const float alpha : {0.25f, 0.5f, 1.0f}) {
    const double expected = ggx_albedo_normal(alpha);
    Scene scene(make_constant_environment(Color(1.0f)));
    RoughMirror m;
    m.alpha = alpha;
    scene.add_sphere({0, 0, 0}, 1.0f, m);
    const Estimate e = trace_normal(scene, options(), 1 << 16);
    EXPECT_LT(e.standard_error, 3e-4) << alpha;
    EXPECT_NEAR(e.mean, expected, 1e-3) << alpha << " albedo " << expected;
  }
}

TEST(RoughGlass, WhiteFurnaceLosesOnlyTheSingleScatteringEnergy) {
  for (const float alpha : {0.001f, 0.2f, 0.6f}) {
    Scene scene(make_constant_environment(Color(1.0f)));
    RoughGlass g;
    g.alpha = alpha;
    scene.add_sphere({0, 0, 0}, 1.0f, g);
    RenderOptions o = options();
    o.max_depth = 16;
    const Estimate e = trace_normal(scene, o, 1 << 15);
    // Never more than it receives; the loss grows with alpha (rays lost below the microsurface:
    // Mitsuba 3's roughdielectric loses the same, 0.940 and 0.613 at alpha 0.2 and 0.6, checked
    // in tests/python/test_rough_materials.py).
    EXPECT_LT(e.mean, 1.0 + 3.0 * e.standard_error) << alpha;
    EXPECT_GT(e.mean, alpha < 0.01f ? 0.999 : alpha < 0.3f ? 0.93 : 0.6) << alpha;
  }
}

// A map of radiance c with one bright texel near the mirror direction +z.
std::shared_ptr<const EnvironmentMap> one_bright_texel(int w, int h, int i, int j, float c, float bright) {
  Image img(w, h, 3, c);
  img.set_rgb(i, j, Color(bright));
  return std::make_shared<const LatLongMap>(img);
}

// int f cos over lat-long texel (i, j) of a w x h map (mapping.h: u = phi / 2 pi with
// d = (sin phi sin theta, cos theta, -cos phi sin theta)), in (phi, cos theta), whose area element
// is the solid angle.
double texel_lobe_integral(double alpha, int w, int h, int i, int j) {
  const int n = 400;
  const double phi0 = 2.0 * kPiT<double> * i / w, phi1 = 2.0 * kPiT<double> * (i + 1) / w;
  const double c0 = std::cos(kPiT<double> * j / h), c1 = std::cos(kPiT<double> * (j + 1) / h);
  double sum = 0.0;
  for (int a = 0; a < n; ++a) {
    const double ct = c0 + (c1 - c0) * (a + 0.5) / n;
    const double st = std::sqrt(1.0 - ct * ct);
    for (int b = 0; b < n; ++b) {
      const double phi = phi0 + (phi1 - phi0) * (b + 0.5) / n;
      const double z = -std::cos(phi) * st;  // the direction's cosine to the normal +z
      sum += ggx_f_cos_normal_view(alpha, z);
    }
  }
  return sum * std::abs(c1 - c0) * (phi1 - phi0) / (double(n) * n);
}

TEST(RoughMirror, BrightTexelUnderConstantMapMatchesQuadrature) {
  const int w = 32, h = 16, i = 17, j = 6;
  const float alpha = 0.3f, c = 0.5f, bright = 200.0f;
  Scene scene(one_bright_texel(w, h, i, j, c, bright));
  RoughMirror m;
  m.alpha = alpha;
  scene.add_sphere({0, 0, 0}, 1.0f, m);
  const double expected =
      c * ggx_albedo_normal(alpha) + (bright - c) * texel_lobe_integral(alpha, w, h, i, j);
  const Estimate e = trace_normal(scene, options(Filter::Nearest), 1 << 16);
  EXPECT_GT(expected, 2.0 * c);  // the texel matters
  EXPECT_NEAR(e.mean, expected, std::max(4.0 * e.standard_error, 1e-3 * expected)) << "se " << e.standard_error;
}

// The three estimators of reflected radiance at one point, without geometry.
TEST(RoughSampling, BsdfEnvironmentAndMisEstimatesAgree) {
  const auto map = one_bright_texel(64, 32, 35, 13, 0.2f, 500.0f);
  const auto env = environment_sampler(map);
  for (const BsdfKind kind : {BsdfKind::RoughConductor, BsdfKind::RoughDielectric, BsdfKind::Lambert}) {
    RoughBsdf b;
    b.kind = kind;
    b.alpha = 0.25f;
    b.eta = 1.5f;
    b.normal = glm::normalize(Vec3(0.1f, 0.2f, 1.0f));
    const Vec3 wo = glm::normalize(Vec3(-0.3f, 0.1f, 1.0f));
    auto radiance = [&](const Vec3& d) { return map->sample(d, Filter::Nearest); };
    Estimate results[3];
    const LightStrategy strategies[3] = {LightStrategy::Bsdf, LightStrategy::Environment, LightStrategy::Mis};
    for (int s = 0; s < 3; ++s) {
      const int n = 150000;
      double sum = 0.0, sum2 = 0.0;
      for (int k = 0; k < n; ++k) {
        const SampleKey key{9, 0, std::uint32_t(k)};
        // Light through the far side (transmission) is unoccluded too: no geometry here.
        const RoughStep step = rough_step(b, wo, env.get(), key, 0, [](const Vec3&) { return true; }, strategies[s]);
        double v = step.lit ? step.light_weight.r * radiance(step.light_direction).r : 0.0;
        if (step.continues) {
          v += step.next.weight.r * radiance(step.next.direction).r *
               escape_weight(env.get(), step.next.pdf, step.next.direction, strategies[s]);
        }
        sum += v;
        sum2 += v * v;
      }
      results[s].mean = sum / n;
      results[s].standard_error = std::sqrt(std::max(0.0, sum2 / n - results[s].mean * results[s].mean) / n);
    }
    const std::string what = "kind " + std::to_string(int(kind));
    for (int a = 0; a < 3; ++a) {
      for (int c = a + 1; c < 3; ++c) {
        const double se = std::hypot(results[a].standard_error, results[c].standard_error);
        EXPECT_NEAR(results[a].mean, results[c].mean, 4.0 * se) << what << " " << a << " vs " << c;
      }
    }
    // MIS is the least noisy of the three here. (The samples are stratified, so these i.i.d.
    // standard errors overstate the true ones: the agreement test is conservative.)
    EXPECT_LT(results[2].standard_error, results[0].standard_error) << what;
  }
}

TEST(RoughMaterials, AlphaZeroIsMirrorAndGlassExactly) {
  const auto map = std::make_shared<const LatLongMap>(builtin_environment("sky", 64));
  const Camera camera = Camera::look_at({0.5f, 2.0f, 5.0f}, {0, 0, 0}, {0, 1, 0}, 40.0f, 24, 24);
  RenderOptions o = options();
  for (int k = 0; k < 2; ++k) {
    Scene smooth(map), rough(map);
    if (k == 0) {
      smooth.add_sphere({0, 0, 0}, 1.0f, Mirror{Color(0.9f, 0.8f, 0.7f)});
      RoughMirror m;
      m.alpha = 0.0f;
      m.tint = Color(0.9f, 0.8f, 0.7f);
      rough.add_sphere({0, 0, 0}, 1.0f, m);
    } else {
      smooth.add_sphere({0, 0, 0}, 1.0f, Glass{1.4f, Color(0.9f, 0.8f, 0.7f), Color(0.0f)});
      RoughGlass g;
      g.alpha = 0.0f;
      g.ior = 1.4f;
      g.tint = Color(0.9f, 0.8f, 0.7f);
      rough.add_sphere({0, 0, 0}, 1.0f, g);
    }
    for (const Mode mode : {Mode::Raytrace, Mode::EnvMap}) {
      o.mode = mode;
      const RenderResult a = render(smooth, camera, o), b = render(rough, camera, o);
      for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 24; ++x) {
          for (int c = 0; c < 3; ++c) ASSERT_EQ(a.image.at(x, y, c), b.image.at(x, y, c)) << k << " " << x << " " << y;
        }
      }
    }
  }
}

TEST(RoughMaterials, SmallAlphaApproachesMirrorWithinNoise) {
  const auto map = std::make_shared<const LatLongMap>(builtin_environment("sky", 64));
  Scene smooth(map), rough(map);
  smooth.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  RoughMirror m;
  m.alpha = 1e-3f;
  rough.add_sphere({0, 0, 0}, 1.0f, m);
  const Estimate a = trace_normal(smooth, options(), 16), b = trace_normal(rough, options(), 2048);
  EXPECT_NEAR(b.mean, a.mean, 2e-3 * a.mean + 4.0 * b.standard_error);
}

// A rough mirror (alpha 0.3) left of the origin and a rough glass (alpha 0.2) right of it, in
// the built-in sky `sky_width` texels wide.
Scene rough_pair(int sky_width) {
  Scene scene(std::make_shared<const LatLongMap>(builtin_environment("sky", sky_width)));
  RoughMirror m;
  m.alpha = 0.3f;
  scene.add_sphere({-1.1f, 0, 0}, 1.0f, m);
  RoughGlass g;
  g.alpha = 0.2f;
  scene.add_sphere({1.1f, 0, 0}, 1.0f, g);
  return scene;
}

TEST(RoughMaterials, BitIdenticalForOneAndTwoThreads) {
  const Scene scene = rough_pair(64);
  const Camera camera = Camera::look_at({0.0f, 1.0f, 6.0f}, {0, 0, 0}, {0, 1, 0}, 40.0f, 32, 24);
  RenderOptions o = options();
  o.spp = 4;
  o.threads = 1;
  const RenderResult a = render(scene, camera, o);
  o.threads = 2;
  const RenderResult b = render(scene, camera, o);
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(a.image.at(x, y, c), b.image.at(x, y, c));
    }
  }
  o.seed = 1;  // and the seed changes the noise
  const RenderResult d = render(scene, camera, o);
  double diff = 0.0;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) diff += std::abs(a.image.at(x, y, 0) - d.image.at(x, y, 0));
  }
  EXPECT_GT(diff, 0.0);
}

// shade_many() draws each round's environment samples together (EnvironmentSampler::sample_many),
// trace() draws them one at a time: the same colours, bit for bit, on rough and lit surfaces.
// It fails if a path used a sample drawn for another path or another bounce.
TEST(RoughMaterials, ShadeManyIsTraceBitForBit) {
  Scene scene = rough_pair(128);
  Diffuse d;
  d.color = Color(0.6f, 0.5f, 0.4f);
  scene.add_sphere({0.0f, -1.6f, -0.5f}, 0.8f, d);
  const RenderOptions o = options();
  const float spread = 1e-3f;
  const RaytraceRenderer tracer(scene, o, spread, false);
  constexpr int kSide = 24;
  std::vector<Ray> rays;
  std::vector<std::optional<Hit>> hits;
  std::vector<SampleKey> keys;
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      Ray ray;
      ray.origin = {0.0f, 0.5f, 6.0f};
      ray.direction = glm::normalize(Vec3(-0.5f + float(i) / kSide, 0.3f - float(j) / kSide, -1.0f));
      rays.push_back(ray);
      hits.push_back(tracer.accel().intersect(ray));
      keys.push_back(SampleKey{7, std::uint32_t(j * kSide + i), std::uint32_t(i % 3)});
    }
  }
  std::vector<ShadedSample> out(rays.size());
  tracer.shade_many(rays.data(), hits.data(), keys.data(), rays.size(), out.data());
  int hit_count = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    hit_count += hits[k] ? 1 : 0;
    const Color one = tracer.trace(rays[k], spread, keys[k]).color;
    for (int c = 0; c < 3; ++c) ASSERT_EQ(out[k].color[c], one[c]) << "ray " << k << " channel " << c;
  }
  EXPECT_GT(hit_count, int(rays.size()) / 5);  // the objects fill a good part of the view
}

}  // namespace
}  // namespace envmap
