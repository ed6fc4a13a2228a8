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
#include "batched_shading_check.h"

namespace envmap {
namespace {

using batched_shading::rotated_sky;
using batched_shading::same;

void expect_shade_many_equals_shade(const Scene& scene, const RenderOptions& options) {
  const Camera camera = Camera::look_at({0.0f, 1.5f, 5.0f}, {0, 0.3f, 0}, {0, 1, 0}, 45.0f, 40, 30);
  batched_shading::expect_shade_many_equals_shade(RaytraceRenderer(scene, camera, options), camera, options.seed);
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
