// Environment mapping's batched shading (EnvmapRenderer::shade_many: misses and specular lobes
// read through render/deferred_radiance.h) against the one-ray-at-a-time shade() it replaces
// in render(): every field of every sample bit for bit, for every filter, on a rotated and
// scaled map (sample_batch's rotation and scale), with mirrors, glass (two lobes, TIR inside the
// teapot's thin parts), split-sum rough lobes mixed with specular ones, lit and textured
// surfaces, and with a parallax-corrected probe; more lookups than one batch holds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/rng.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/probe.h"
#include "envmap/render/deferred_radiance.h"
#include "envmap/render/envmap_renderer.h"
#include "envmap/render/render.h"
#include "batched_shading_check.h"

namespace envmap {
namespace {

using batched_shading::rotated_sky;

int expect_shade_many_equals_shade(const Scene& scene, const RenderOptions& options) {
  const Camera camera = Camera::look_at({0.0f, 1.5f, 5.0f}, {0, 0.3f, 0}, {0, 1, 0}, 45.0f, 48, 36);
  return batched_shading::expect_shade_many_equals_shade(EnvmapRenderer(scene, camera, options), camera, options.seed);
}

constexpr Filter kFilters[] = {Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area};

// The check under every filter, with `probe` (or none) as the render's probe.
void expect_shade_many_equals_shade_for_every_filter(const Scene& scene,
                                                     const std::shared_ptr<const Probe>& probe = nullptr) {
  for (const Filter filter : kFilters) {
    SCOPED_TRACE(std::string(kFilterNames.name(filter)));
    RenderOptions options;
    options.mode = Mode::EnvMap;
    options.filter = filter;
    options.probe = probe;
    EXPECT_GT(expect_shade_many_equals_shade(scene, options), 300);
  }
}

TEST(EnvmapBatchedShading, ShadeManyEqualsShadeOnMirrorsAndGlass) {
  Scene scene(rotated_sky());
  scene.add_teapot(4, Glass{1.5f, Color(0.9f, 1.0f, 0.8f)});
  scene.add_sphere({1.6f, 0.5f, 0}, 0.6f, Mirror{});
  scene.add_sphere({-1.7f, 0.4f, 0}, 0.5f, Emissive{Color(0.3f, 0.2f, 0.1f)});
  expect_shade_many_equals_shade_for_every_filter(scene);
}

TEST(EnvmapBatchedShading, ShadeManyEqualsShadeOnRoughLitAndTexturedSurfaces) {
  Scene scene(rotated_sky());
  RoughMirror rough_mirror;
  rough_mirror.alpha = 0.3f;
  scene.add_sphere({-1.1f, 0.3f, 0}, 0.8f, rough_mirror);
  RoughGlass rough_glass;  // a rough reflection and a rough transmission lobe
  rough_glass.alpha = 0.2f;
  scene.add_sphere({1.1f, 0.3f, 0}, 0.8f, rough_glass);
  scene.add_sphere({0.0f, 1.4f, -0.5f}, 0.5f, Mirror{});
  Phong chrome;  // texgen Reflection: the texture stage reads the environment
  chrome.specular = Color(0.5f);
  chrome.texgen = TexGen::Reflection;
  scene.add_sphere({0.0f, 0.3f, 1.2f}, 0.4f, chrome);
  scene.add_sphere({0.0f, -100.5f, 0}, 100.0f, Diffuse{});
  expect_shade_many_equals_shade_for_every_filter(scene);
}

TEST(EnvmapBatchedShading, ShadeManyEqualsShadeWithAParallaxProbe) {
  Scene scene(rotated_sky());
  scene.add_teapot(4, Glass{1.5f, Color(1.0f)});
  RoughMirror rough_mirror;
  rough_mirror.alpha = 0.25f;
  scene.add_sphere({1.6f, 0.5f, 0}, 0.6f, rough_mirror);
  scene.add_sphere({-1.6f, 0.5f, 0}, 0.6f, Mirror{});
  const auto probe_map = std::make_shared<LatLongMap>(builtin_environment("axes", 64));
  expect_shade_many_equals_shade_for_every_filter(
      scene, std::make_shared<Probe>(probe_map, Vec3(0.0f, 0.5f, 0.0f), BoxProxy{Vec3(-4.0f), Vec3(4.0f)}));
}

// A miss's queued lookup starts from -0 so that a texel of -0 (read as it is by Nearest) sums
// to -0 as shade()'s direct read does; starting from +0 would give +0 there.
TEST(EnvmapBatchedShading, MissesKeepTheSignOfANegativeZeroTexel) {
  Image sky = builtin_environment("sky", 128);
  for (int y = sky.height() / 2; y < sky.height(); ++y)  // below the horizon, every other column
    for (int x = 0; x < sky.width(); x += 2)
      for (int c = 0; c < sky.channels(); ++c) sky.at(x, y, c) = -0.0f;
  Scene scene(std::make_shared<LatLongMap>(std::move(sky)));
  scene.add_sphere({0, 0.3f, 0}, 0.6f, Mirror{});
  RenderOptions options;
  options.mode = Mode::EnvMap;
  options.filter = Filter::Nearest;
  EXPECT_GT(expect_shade_many_equals_shade(scene, options), 50);  // the mirror is in view
}

}  // namespace
}  // namespace envmap
