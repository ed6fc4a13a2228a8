// The vectorised direct-sphere test (sphere_batch.h) against the one-ray closed form
// (sphere_intersect.h) bit for bit, and EmbreeScene::intersect_many against intersect() on the
// rays where the two could part: origins inside and on the spheres, ranges that cut a root
// off, grazing rays, batch sizes that leave partial vectors.
#include "envmap/accel/sphere_batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "envmap/accel/embree_scene.h"
#include "envmap/accel/sphere_intersect.h"
#include "envmap/core/simd_path.h"
#include "envmap/geometry/shapes.h"

namespace envmap {
namespace {

constexpr SimdPath kSimdPaths[] = {SimdPath::Baseline, SimdPath::Avx2};

std::vector<DirectSphere> test_spheres() {
  return {{Vec3(0.0f), 1.0f, 0}, {Vec3(1.5f, 0.2f, -0.3f), 0.6f, 1}, {Vec3(-0.4f, 1.1f, 0.5f), 0.3f, 2}};
}

// Rays of every kind: from far outside, from inside a sphere, from points on its surface going
// in and out, nearly tangent; ranges [t_min, t_max] that are open, that end before the near
// root, or that start between the roots.
std::vector<Ray> test_rays(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const std::vector<DirectSphere> spheres = test_spheres();
  std::vector<Ray> rays(n);
  for (std::size_t k = 0; k < n; ++k) {
    Ray& r = rays[k];
    const Vec3 d = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    const DirectSphere& s = spheres[k % spheres.size()];
    switch (k % 5) {
      case 0:  // outside, aimed near the sphere
        r.origin = s.center + 4.0f * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
        r.direction = glm::normalize(s.center + 0.9f * s.radius * d - r.origin);
        break;
      case 1:  // inside
        r.origin = s.center + 0.5f * s.radius * unit(rng) * d;
        r.direction = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
        break;
      case 2:  // on the surface, either way
        r.origin = s.center + s.radius * d;
        r.direction = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
        break;
      case 3: {  // nearly tangent: aimed at a point just off the silhouette
        r.origin = s.center + Vec3(0.0f, 0.0f, 5.0f);
        const Vec3 side = glm::normalize(glm::cross(d, Vec3(0.0f, 0.0f, 1.0f)));
        r.direction = glm::normalize(s.center + s.radius * (1.0f + 1e-4f * normal(rng)) * side - r.origin);
        break;
      }
      default:  // anywhere
        r.origin = 3.0f * Vec3(normal(rng), normal(rng), normal(rng));
        r.direction = d;
    }
    switch (k % 7) {
      case 0:
        r.t_max = 0.5f + 4.0f * unit(rng);  // may end before a root
        break;
      case 1:
        r.t_min = 2.0f * unit(rng);  // may start between the roots
        break;
      default:
        break;
    }
  }
  return rays;
}

TEST(SphereBatch, EveryPathAndBatchSizeGivesTheOneRayBits) {
  const std::vector<DirectSphere> spheres = test_spheres();
  const std::vector<Ray> all = test_rays(701, 7);
  int hits = 0, misses = 0;
  for (const SimdPath path : kSimdPaths) {
    for (const std::size_t count : {std::size_t(1), std::size_t(7), std::size_t(16), std::size_t(37), all.size()}) {
      std::vector<float> ox(count), oy(count), oz(count), dx(count), dy(count), dz(count), t_min(count), t(count);
      for (std::size_t k = 0; k < count; ++k) {
        const Ray& r = all[k];
        ox[k] = r.origin.x, oy[k] = r.origin.y, oz[k] = r.origin.z;
        dx[k] = r.direction.x, dy[k] = r.direction.y, dz[k] = r.direction.z;
        t_min[k] = r.t_min, t[k] = r.t_max;
      }
      std::vector<std::uint32_t> id(count), found(count);
      std::vector<float> nx(count), ny(count), nz(count);
      nearest_spheres(spheres.data(), spheres.size(),
                      RayArrays{ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), t_min.data()}, count,
                      SphereHits{t.data(), id.data(), found.data(), nx.data(), ny.data(), nz.data()}, path);
      for (std::size_t k = 0; k < count; ++k) {
        // The one-ray loop: each sphere in turn, narrowing t_max.
        Ray r = all[k];
        bool expected = false;
        std::uint32_t expected_id = 0;
        for (const DirectSphere& s : spheres) {
          float hit_t = 0.0f;
          if (intersect_sphere(s.center, s.radius, r, hit_t)) r.t_max = hit_t, expected_id = s.id, expected = true;
        }
        ASSERT_EQ(found[k] != 0, expected) << "ray " << k << " of " << count;
        if (!expected) {
          EXPECT_EQ(t[k], all[k].t_max) << "ray " << k;  // a miss leaves t_max
          ++misses;
          continue;
        }
        ++hits;
        EXPECT_EQ(t[k], r.t_max) << "ray " << k;
        EXPECT_EQ(id[k], expected_id) << "ray " << k;
        const Vec3 n = sphere_normal(spheres[expected_id].center, all[k].origin, all[k].direction, r.t_max);
        EXPECT_EQ(Vec3(nx[k], ny[k], nz[k]), n) << "ray " << k;
      }
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 200);
}

// The branch-free test against the root of the quadratic in double: the nearer root in
// [t_min, t_max], else the farther one.
TEST(SphereBatch, OneRayTestTakesTheNearerRootInRangeElseTheFarther) {
  const std::vector<DirectSphere> spheres = test_spheres();
  const std::vector<Ray> rays = test_rays(2000, 11);
  int near = 0, far = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const Ray& r = rays[k];
    const DirectSphere& s = spheres[k % spheres.size()];
    const DVec3 f = DVec3(r.origin) - DVec3(s.center), d(r.direction);
    const double b = glm::dot(f, d), c = glm::dot(f, f) - double(s.radius) * s.radius;
    const double disc = b * b - c;
    float t = 0.0f;
    const bool hit = intersect_sphere(s.center, s.radius, r, t);
    if (std::abs(disc) < 1e-3) continue;  // grazing: hit or miss is ill-conditioned
    double expected = -1.0;
    if (disc > 0.0) {
      const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
      const double slack = 1e-5 * std::max(1.0, std::abs(t1));  // roots at the range's ends
      if (std::abs(t0 - r.t_min) < slack || std::abs(t0 - r.t_max) < slack || std::abs(t1 - r.t_min) < slack ||
          std::abs(t1 - r.t_max) < slack)
        continue;
      if (t0 >= r.t_min && t0 <= r.t_max) {
        expected = t0, ++near;
      } else if (t1 >= r.t_min && t1 <= r.t_max) {
        expected = t1, ++far;
      }
    }
    ASSERT_EQ(hit, expected >= 0.0) << "ray " << k;
    if (hit) {
      EXPECT_NEAR(t, expected, 1e-5 * std::max(1.0, expected)) << "ray " << k;
    }
  }
  EXPECT_GT(near, 300);
  EXPECT_GT(far, 300);  // rays from inside, and ranges that start between the roots
}

// intersect_many, both ways of taking the rays, gives intersect()'s hits bit for bit: on direct
// spheres alone (Embree not called), beside a mesh (the spheres narrow Embree's range) and on
// the mesh alone (no sphere to test).
TEST(SphereBatch, IntersectManyEqualsIntersectWithAndWithoutAMesh) {
  enum class Content { Spheres, SpheresAndMesh, Mesh };
  for (const Content content : {Content::Spheres, Content::SpheresAndMesh, Content::Mesh}) {
    const bool with_mesh = content != Content::Spheres;
    EmbreeScene scene;
    if (content != Content::Mesh)
      for (const DirectSphere& s : test_spheres()) scene.add_sphere(s.center, s.radius);
    if (with_mesh) scene.add_mesh(make_torus(1.2f, 0.25f, 48, 24));
    scene.commit();
    const std::vector<Ray> rays = test_rays(1003, 5);
    for (const RayCoherence coherence : {RayCoherence::Coherent, RayCoherence::Scattered}) {
      std::vector<std::optional<Hit>> many(rays.size());
      scene.intersect_many(rays.data(), many.data(), rays.size(), coherence);
      int hits = 0;
      for (std::size_t k = 0; k < rays.size(); ++k) {
        const std::optional<Hit> one = scene.intersect(rays[k]);
        ASSERT_EQ(bool(many[k]), bool(one)) << "ray " << k;
        if (!one) continue;
        ++hits;
        EXPECT_EQ(many[k]->geometry_id, one->geometry_id) << "ray " << k;
        EXPECT_EQ(many[k]->primitive_id, one->primitive_id) << "ray " << k;
        EXPECT_EQ(many[k]->t, one->t) << "ray " << k;
        EXPECT_EQ(many[k]->barycentric, one->barycentric) << "ray " << k;
        EXPECT_EQ(many[k]->geometric_normal, one->geometric_normal) << "ray " << k;
      }
      EXPECT_GT(hits, content == Content::Mesh ? 100 : 600) << "content " << int(content);
    }
  }
}

}  // namespace
}  // namespace envmap
