// EmbreeScene against the simplest geometry: one triangle, a unit sphere (closed forms).
#include "envmap/accel/embree_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/geometry/shapes.h"

namespace envmap {
namespace {

// float32 intersection of O(1) geometry: a few ulps of t ~ 1..10.
constexpr float kTol = 1e-5f;

Mesh one_triangle() {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {IVec3(0, 1, 2)};
  return m;
}

Ray ray(Vec3 o, Vec3 d, float t_min = 0.0f, float t_max = std::numeric_limits<float>::infinity()) {
  return Ray{o, glm::normalize(d), t_min, t_max};
}

TEST(EmbreeSceneTest, OneTriangleHitHasDistanceBarycentricsAndWindingNormal) {
  EmbreeScene scene;
  EXPECT_EQ(scene.add_mesh(one_triangle()), 0u);
  scene.commit();
  const auto hit = scene.intersect(ray(Vec3(0.25f, 0.5f, 2.0f), Vec3(0, 0, -1)));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.0f, kTol);
  EXPECT_EQ(hit->geometry_id, 0u);
  EXPECT_EQ(hit->primitive_id, 0u);
  // point = (1-u-v) p0 + u p1 + v p2 with p1 = +x, p2 = +y: (u, v) = (x, y).
  EXPECT_NEAR(hit->barycentric.x, 0.25f, kTol);
  EXPECT_NEAR(hit->barycentric.y, 0.5f, kTol);
  // (p1 - p0) x (p2 - p0) = x cross y = +z, unit, whichever side the ray comes from.
  EXPECT_NEAR(hit->geometric_normal.z, 1.0f, kTol);
  const auto back = scene.intersect(ray(Vec3(0.25f, 0.25f, -3.0f), Vec3(0, 0, 1)));
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->t, 3.0f, kTol);
  EXPECT_NEAR(back->geometric_normal.z, 1.0f, kTol);
}

TEST(EmbreeSceneTest, MissOutsideTriangleAndEmptyDirection) {
  EmbreeScene scene;
  scene.add_mesh(one_triangle());
  scene.commit();
  EXPECT_FALSE(scene.intersect(ray(Vec3(0.75f, 0.75f, 1.0f), Vec3(0, 0, -1))));  // beyond the hypotenuse
  EXPECT_FALSE(scene.intersect(ray(Vec3(0.25f, 0.25f, 1.0f), Vec3(0, 0, 1))));   // pointing away
}

TEST(EmbreeSceneTest, TMinAndTMaxBoundTheHit) {
  EmbreeScene scene;
  scene.add_mesh(one_triangle());
  scene.commit();
  const Vec3 o(0.2f, 0.2f, 2.0f), d(0, 0, -1);
  EXPECT_TRUE(scene.intersect(ray(o, d, 1.9f, 2.1f)));
  EXPECT_FALSE(scene.intersect(ray(o, d, 2.1f)));
  EXPECT_FALSE(scene.intersect(ray(o, d, 0.0f, 1.9f)));
  EXPECT_TRUE(scene.occluded(ray(o, d, 0.0f, 2.1f)));
  EXPECT_FALSE(scene.occluded(ray(o, d, 0.0f, 1.9f)));
  EXPECT_FALSE(scene.occluded(ray(o, d, 2.1f)));
}

// Closed form for the unit sphere at c: t = -b ± sqrt(b² - (|o-c|² - r²)), b = d·(o-c).
TEST(EmbreeSceneTest, UnitSphereFromOutsideAndInsideMatchesClosedForm) {
  EmbreeScene scene;
  const Vec3 c(0.5f, -0.25f, 1.0f);
  EXPECT_EQ(scene.add_sphere(c, 1.0f), 0u);
  scene.commit();
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  int checked_inside = 0, checked_outside = 0;
  for (int k = 0; k < 2000; ++k) {
    const bool inside = k % 2 == 1;
    const Vec3 o = c + (inside ? 0.9f : 3.0f) * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    // From inside any direction; from outside aimed near the centre so most rays hit.
    const Vec3 dir = inside ? glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)))
                            : glm::normalize(c + 0.7f * Vec3(normal(rng), normal(rng), normal(rng)) - o);
    const Vec3 oc = o - c;
    const double b = glm::dot(DVec3(dir), DVec3(oc));
    const double disc = b * b - (glm::dot(DVec3(oc), DVec3(oc)) - 1.0);
    const auto hit = scene.intersect(ray(o, dir));
    if (disc <= 1e-4) {  // clear misses and grazing rays are not compared
      if (disc < -1e-4) {
        EXPECT_FALSE(hit) << "k=" << k;
      }
      continue;
    }
    const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
    const double expected = t0 > 0 ? t0 : t1;
    if (expected <= 0) {
      EXPECT_FALSE(hit) << "k=" << k;
      continue;
    }
    ASSERT_TRUE(hit) << "k=" << k << (inside ? " inside" : " outside");
    EXPECT_NEAR(hit->t, expected, 1e-4) << "k=" << k;
    const Vec3 p = o + hit->t * dir;
    const Vec3 outward = glm::normalize(p - c);
    EXPECT_NEAR(glm::length(hit->geometric_normal), 1.0f, kTol);
    EXPECT_GT(glm::dot(hit->geometric_normal, outward), 0.9999f) << "k=" << k;
    EXPECT_EQ(hit->primitive_id, 0u);
    (inside ? checked_inside : checked_outside)++;
  }
  EXPECT_EQ(checked_inside, 1000);  // every ray from inside hits the far side
  EXPECT_GT(checked_outside, 500);
}

TEST(EmbreeSceneTest, RayStartingOnSphereSurfaceGoingInHitsFarSide) {
  // Glass: a refracted ray starts at the surface, offset by t_min, and must find the exit point.
  EmbreeScene scene;
  scene.add_sphere(Vec3(0.0f), 1.0f);
  scene.commit();
  const auto hit = scene.intersect(ray(Vec3(0, 0, 1), Vec3(0, 0, -1), 1e-4f));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.0f, 1e-5f);
  EXPECT_NEAR(hit->geometric_normal.z, -1.0f, kTol);  // outward at the exit point (0, 0, -1)
}

TEST(EmbreeSceneTest, GeometryIdsAreDenseInOrderAndClosestWins) {
  EmbreeScene scene;
  Mesh far_tri = one_triangle();
  for (Vec3& p : far_tri.positions) p.z = -5.0f;
  EXPECT_EQ(scene.add_mesh(far_tri), 0u);
  EXPECT_EQ(scene.add_sphere(Vec3(0.2f, 0.2f, 0.0f), 0.5f), 1u);
  EXPECT_EQ(scene.add_mesh(one_triangle()), 2u);
  EXPECT_EQ(scene.geometry_count(), 3u);
  scene.commit();
  const auto hit = scene.intersect(ray(Vec3(0.2f, 0.2f, 10.0f), Vec3(0, 0, -1)));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geometry_id, 1u);
  EXPECT_NEAR(hit->t, 9.5f, kTol);
  const auto below = scene.intersect(ray(Vec3(0.2f, 0.2f, -1.0f), Vec3(0, 0, -1)));
  ASSERT_TRUE(below);
  EXPECT_EQ(below->geometry_id, 0u);
  EXPECT_NEAR(below->t, 4.0f, kTol);
}

TEST(EmbreeSceneTest, IntersectBeforeCommitThrows) {
  EmbreeScene scene;
  scene.add_mesh(one_triangle());
  EXPECT_THROW(scene.intersect(ray(Vec3(0.2f, 0.2f, 1.0f), Vec3(0, 0, -1))), Error);
  EXPECT_THROW(scene.occluded(ray(Vec3(0.2f, 0.2f, 1.0f), Vec3(0, 0, -1))), Error);
  scene.commit();
  EXPECT_NO_THROW(scene.intersect(ray(Vec3(0.2f, 0.2f, 1.0f), Vec3(0, 0, -1))));
  scene.add_sphere(Vec3(5.0f), 1.0f);  // a later add needs a new commit
  EXPECT_THROW(scene.intersect(ray(Vec3(0.2f, 0.2f, 1.0f), Vec3(0, 0, -1))), Error);
}

TEST(EmbreeSceneTest, BadGeometryIsRejectedWithTheValue) {
  EmbreeScene scene;
  EXPECT_THROW(scene.add_sphere(Vec3(0.0f), 0.0f), InvalidArgument);
  EXPECT_THROW(scene.add_sphere(Vec3(NAN, 0.0f, 0.0f), 1.0f), InvalidArgument);
  Mesh bad = one_triangle();
  bad.triangles[0].z = 3;
  try {
    scene.add_mesh(bad);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("index 3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scene.geometry_count(), 0u);
}

std::vector<Ray> random_rays_at_origin(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::vector<Ray> rays(n);
  for (Ray& r : rays) {
    r.origin = 3.0f * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    const Vec3 target = 0.8f * Vec3(normal(rng), normal(rng), normal(rng));
    r.direction = glm::normalize(target - r.origin);
  }
  return rays;
}

// tol = 0: bit-identical. Otherwise t, barycentrics and normals within tol (relative for t).
void expect_same(const std::optional<Hit>& a, const std::optional<Hit>& b, std::size_t k, float tol = 0.0f) {
  ASSERT_EQ(bool(a), bool(b)) << "ray " << k;
  if (!a) return;
  EXPECT_EQ(a->geometry_id, b->geometry_id) << "ray " << k;
  EXPECT_EQ(a->primitive_id, b->primitive_id) << "ray " << k;
  if (tol == 0.0f) {
    EXPECT_EQ(a->t, b->t) << "ray " << k;
    EXPECT_EQ(a->barycentric, b->barycentric) << "ray " << k;
    EXPECT_EQ(a->geometric_normal, b->geometric_normal) << "ray " << k;
  } else {
    EXPECT_NEAR(a->t, b->t, tol * b->t) << "ray " << k;
    EXPECT_NEAR(glm::length(a->barycentric - b->barycentric), 0.0f, tol) << "ray " << k;
    EXPECT_NEAR(glm::length(a->geometric_normal - b->geometric_normal), 0.0f, tol) << "ray " << k;
  }
}

EmbreeScene torus_and_sphere() {
  EmbreeScene scene;
  scene.add_mesh(make_torus(1.0f, 0.3f, 48, 24));
  scene.add_sphere(Vec3(0.0f), 0.5f);
  scene.commit();
  return scene;
}

TEST(EmbreeSceneTest, IntersectManyEqualsIntersect) {
  const EmbreeScene scene = torus_and_sphere();
  const auto rays = random_rays_at_origin(1003, 11);  // not a multiple of any packet width
  std::vector<std::optional<Hit>> many(rays.size());
  scene.intersect_many(rays.data(), many.data(), rays.size());
  int hits = 0;
  // Bit for bit: the sphere is intersected directly, by one test for both; Embree's kernels
  // give the torus the same bits in packets as alone. (Embree's own 16-wide and single-ray
  // sphere kernels differ by 2 ulp of t: kDirectSpheres + 1 spheres are checked below.)
  for (std::size_t k = 0; k < rays.size(); ++k) {
    expect_same(many[k], scene.intersect(rays[k]), k);
    hits += bool(many[k]);
  }
  EXPECT_GT(hits, 500);
  EXPECT_LT(hits, 1003);
}

// More than kDirectSpheres spheres go to Embree: the nearest hit of each ray, its id and
// occluded() against the closed form in double over all of them, through both paths
// (intersect and intersect_many), so that Embree's spheres and the direct ones agree.
TEST(EmbreeSceneTest, SpheresPastTheDirectLimitGoToEmbreeAndMatchTheClosedForm) {
  for (const std::size_t count : {kDirectSpheres, kDirectSpheres + 1}) {
    EmbreeScene scene;
    std::vector<std::pair<Vec3, float>> spheres;
    for (std::size_t k = 0; k < count; ++k) {
      const float a = 2.0f * 3.14159265f * float(k) / float(count);
      spheres.push_back({Vec3(2.0f * std::cos(a), 0.3f * float(k % 3), 2.0f * std::sin(a)), 0.4f + 0.05f * float(k)});
      EXPECT_EQ(scene.add_sphere(spheres.back().first, spheres.back().second), k);
    }
    scene.commit();
    const auto rays = random_rays_at_origin(2000, 3);
    std::vector<std::optional<Hit>> many(rays.size());
    scene.intersect_many(rays.data(), many.data(), rays.size());
    int hits = 0;
    for (std::size_t k = 0; k < rays.size(); ++k) {
      double best = INFINITY;
      std::uint32_t best_id = 0;
      bool grazing = false;  // hit or miss, and t, are ill-conditioned: not compared
      for (std::size_t s = 0; s < count; ++s) {
        const DVec3 oc = DVec3(rays[k].origin) - DVec3(spheres[s].first), d(rays[k].direction);
        const double b = glm::dot(d, oc), r = spheres[s].second;
        const double disc = b * b - (glm::dot(oc, oc) - r * r);
        grazing |= std::abs(disc) < 1e-3;
        if (disc < 0) continue;
        const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
        const double t = t0 > 0 ? t0 : t1;
        if (t > 0 && t < best) best = t, best_id = std::uint32_t(s);
      }
      if (grazing) continue;
      const auto one = scene.intersect(rays[k]);
      ASSERT_EQ(bool(one), best < INFINITY) << "count " << count << " ray " << k;
      ASSERT_EQ(bool(many[k]), bool(one)) << "count " << count << " ray " << k;
      EXPECT_EQ(scene.occluded(rays[k]), bool(one)) << "count " << count << " ray " << k;
      if (!one) continue;
      ++hits;
      EXPECT_EQ(one->geometry_id, best_id) << "count " << count << " ray " << k;
      EXPECT_NEAR(one->t, best, 1e-5 * best) << "count " << count << " ray " << k;
      expect_same(many[k], one, k, 1e-5f);
      Ray shorter = rays[k];
      shorter.t_max = one->t * 0.999f;
      EXPECT_FALSE(scene.occluded(shorter)) << "count " << count << " ray " << k;
    }
    EXPECT_GT(hits, 400);
  }
}

TEST(EmbreeSceneTest, ParallelIntersectGivesTheSerialHits) {
  const EmbreeScene scene = torus_and_sphere();
  const auto rays = random_rays_at_origin(20000, 5);
  // Same chunks (so the same packets) on 1 and on all threads: results must be bit-identical.
  std::vector<std::optional<Hit>> serial(rays.size()), parallel(rays.size()), single(rays.size());
  for (auto [threads, out] : {std::pair{1, &serial}, std::pair{0, &parallel}}) {
    parallel_for(rays.size(), 40, threads, [&, out = out](std::size_t begin, std::size_t end) {
      scene.intersect_many(rays.data() + begin, out->data() + begin, end - begin);
    });
  }
  parallel_for(rays.size(), 64, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) single[k] = scene.intersect(rays[k]);
  });
  for (std::size_t k = 0; k < rays.size(); ++k) {
    expect_same(parallel[k], serial[k], k);
    expect_same(single[k], scene.intersect(rays[k]), k);
  }
}

TEST(EmbreeSceneTest, MovedSceneStillIntersects) {
  EmbreeScene a;
  a.add_sphere(Vec3(0.0f), 1.0f);
  a.commit();
  EmbreeScene b = std::move(a);
  const auto hit = b.intersect(ray(Vec3(0, 0, 5), Vec3(0, 0, -1)));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.0f, kTol);
}

}  // namespace
}  // namespace envmap
