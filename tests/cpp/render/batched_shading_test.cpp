// The ray tracer's batched shading (RaytraceRenderer::shade_many, render/deferred_radiance.h)
// against the one-ray-at-a-time path it replaces in render(): every field of every sample bit
// for bit, on scenes whose paths make far more map reads than one batch holds (flushes in the
// middle of a path), with a rotated and scaled map and trilinear filtering; and DeferredRadiance
// against EnvironmentMap::sample summed term by term.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "envmap/core/rng.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/render/deferred_radiance.h"
#include "envmap/render/raytrace_renderer.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

// Bitwise equality of floats (NaN payloads included), so -0 vs 0 or a rounding change fails.
bool same(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }
bool same(const Vec3& a, const Vec3& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }

std::shared_ptr<const EnvironmentMap> rotated_sky() {
  const auto sky = std::make_shared<LatLongMap>(builtin_environment("sky", 128));
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  return sky->with_transform(Mat3(c, 0, -s, 0, 1, 0, s, 0, c), 1.7f);
}

void expect_shade_many_equals_shade(const Scene& scene, RenderOptions options) {
  const Camera camera = Camera::look_at({0.0f, 1.5f, 5.0f}, {0, 0.3f, 0}, {0, 1, 0}, 45.0f, 40, 30);
  const RaytraceRenderer tracer(scene, camera, options);
  const std::size_t n = std::size_t(camera.width()) * std::size_t(camera.height());
  std::vector<Ray> rays(n);
  std::vector<std::optional<Hit>> hits(n);
  std::vector<SampleKey> keys(n);
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(camera.width()) + std::size_t(x);
      rays[p] = camera.ray(x, y, 1, 4);
      keys[p] = SampleKey{options.seed, std::uint32_t(p), 1};
    }
  }
  tracer.accel().intersect_many(rays.data(), hits.data(), n);
  std::vector<ShadedSample> batched(n);
  tracer.shade_many(rays.data(), hits.data(), keys.data(), n, batched.data());
  int lit = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const ShadedSample one = tracer.shade(rays[p], hits[p], keys[p]);
    const ShadedSample& many = batched[p];
    ASSERT_TRUE(same(one.color, many.color)) << "pixel " << p << ": " << one.color.r << " vs " << many.color.r;
    ASSERT_TRUE(same(one.depth, many.depth) && same(one.normal, many.normal) && same(one.position, many.position) &&
                same(one.object_id, many.object_id) && same(one.direction, many.direction) &&
                same(one.uv.x, many.uv.x) && same(one.uv.y, many.uv.y))
        << "pixel " << p;
    ASSERT_EQ(one.label, many.label) << "pixel " << p;
    ASSERT_EQ(one.flags, many.flags) << "pixel " << p;
    lit += one.color.r > 0.0f;
  }
  EXPECT_GT(lit, int(n) / 2);  // the comparison is not of black images
}

TEST(BatchedShading, ShadeManyEqualsShadeOnGlassMirrorsAndWalls) {
  Scene scene(rotated_sky());
  scene.add_teapot(4, Glass{1.5f, Color(0.9f, 1.0f, 0.8f)});
  scene.add_sphere({1.6f, 0.5f, 0}, 0.6f, Mirror{});
  scene.add_box({-5, -1, -5}, {5, 5, 5}, Diffuse{}, Role::Environment);
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.filter = Filter::Trilinear;
  options.max_depth = 12;
  expect_shade_many_equals_shade(scene, options);
  options.fresnel = FresnelMode::Sample;
  expect_shade_many_equals_shade(scene, options);
}

TEST(BatchedShading, ShadeManyEqualsShadeOnRoughAndLitSurfaces) {
  Scene scene(rotated_sky());
  RoughMirror rough_mirror;
  rough_mirror.alpha = 0.3f;
  scene.add_sphere({-1.1f, 0.3f, 0}, 0.8f, rough_mirror);
  RoughGlass rough_glass;
  rough_glass.alpha = 0.2f;
  scene.add_sphere({1.1f, 0.3f, 0}, 0.8f, rough_glass);
  scene.add_sphere({0.0f, -100.5f, 0}, 100.0f, Diffuse{});
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.filter = Filter::Bilinear;
  options.max_depth = 8;
  options.seed = 3;
  expect_shade_many_equals_shade(scene, options);
}

// More terms than one batch holds, in one slot and interleaved over slots, constants and
// lookups mixed, some MIS-weighted: the same sums as adding factor * sample() one by one.
TEST(DeferredRadiance, SumsEqualTermByTermLookups) {
  const auto map = rotated_sky();
  for (const Filter filter : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear}) {
    constexpr std::size_t kSlots = 3, kTerms = 3 * DeferredRadiance::kCapacity + 17;
    std::vector<ShadedSample> deferred_out(kSlots);
    std::vector<Color> expected(kSlots, Color(0.0f));
    DeferredRadiance deferred(*map, filter, deferred_out.data());
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (std::size_t k = 0; k < kTerms; ++k) {
      const std::uint32_t slot = std::uint32_t(k % 7 == 0 ? 0 : k % kSlots);
      const Color factor(u(rng) + 1.5f, u(rng) + 1.5f, u(rng) + 1.5f);
      if (k % 5 == 0) {
        deferred.add(slot, factor);
        expected[slot] += factor;
        continue;
      }
      const Vec3 d = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
      const float cone = 0.1f * (u(rng) + 1.0f);
      const bool weighted = k % 3 == 0;
      const float mis = 0.5f * (u(rng) + 1.0f);
      deferred.add_lookup(slot, factor, d, cone, weighted, mis);
      const Color l = factor * map->sample(d, filter, cone);
      expected[slot] += weighted ? l * mis : l;
    }
    deferred.flush();
    for (std::size_t s = 0; s < kSlots; ++s) EXPECT_TRUE(same(deferred_out[s].color, expected[s])) << "slot " << s;
  }
}

}  // namespace
}  // namespace envmap
