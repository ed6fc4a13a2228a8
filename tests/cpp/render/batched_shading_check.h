#pragma once
// What the batched-shading tests of both renderers share: bitwise float equality, a rotated and
// scaled map (sample_batch's transform path), and the check that a renderer's shade_many over a
// whole image equals its one-ray-at-a-time shade() in every field of every sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/render/deferred_radiance.h"
#include "envmap/render/render.h"

namespace envmap::batched_shading {

// Bitwise equality of floats (NaN payloads included), so -0 vs 0 or a rounding change fails.
inline bool same(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }
inline bool same(const Vec3& a, const Vec3& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }

inline std::shared_ptr<const EnvironmentMap> rotated_sky() {
  const auto sky = std::make_shared<LatLongMap>(builtin_environment("sky", 128));
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  return sky->with_transform(Mat3(c, 0, -s, 0, 1, 0, s, 0, c), 1.7f);
}

// shade_many over every pixel of `camera` (more than DeferredRadiance::kCapacity of them, so
// flushes fall inside pixels' term lists) against shade() pixel by pixel; reports the first
// differing pixel only. Returns the number of pixels whose primary ray hit an object.
template <class Renderer>
int expect_shade_many_equals_shade(const Renderer& renderer, const Camera& camera, std::uint32_t seed) {
  const std::size_t n = std::size_t(camera.width()) * std::size_t(camera.height());
  EXPECT_GT(n, DeferredRadiance::kCapacity);
  std::vector<Ray> rays(n);
  std::vector<std::optional<Hit>> hits(n);
  std::vector<SampleKey> keys(n);
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(camera.width()) + std::size_t(x);
      rays[p] = camera.ray(x, y, 1, 4);
      keys[p] = SampleKey{seed, std::uint32_t(p), 1};
    }
  }
  renderer.accel().intersect_many(rays.data(), hits.data(), n);
  std::vector<ShadedSample> batched(n);
  renderer.shade_many(rays.data(), hits.data(), keys.data(), n, batched.data());
  int hit = 0, nonzero = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const ShadedSample one = renderer.shade(rays[p], hits[p], keys[p]);
    const ShadedSample& many = batched[p];
    EXPECT_TRUE(same(one.color, many.color)) << "pixel " << p << ": " << one.color.r << " vs " << many.color.r;
    EXPECT_TRUE(same(one.depth, many.depth) && same(one.normal, many.normal) && same(one.position, many.position) &&
                same(one.object_id, many.object_id) && same(one.direction, many.direction) &&
                same(one.uv.x, many.uv.x) && same(one.uv.y, many.uv.y))
        << "pixel " << p;
    EXPECT_EQ(one.label, many.label) << "pixel " << p;
    EXPECT_EQ(one.flags, many.flags) << "pixel " << p;
    if (::testing::Test::HasFailure()) return hit;  // one pixel's report, not thousands
    hit += bool(hits[p]);
    nonzero += one.color.r > 0.0f;
  }
  EXPECT_GT(nonzero, int(n) / 2);  // the comparison is not of black images
  return hit;
}

}  // namespace envmap::batched_shading
