#pragma once
/// Ray intersection through Embree (with embree_device.h, the only Embree user; Embree 3 and 4
/// differences stay in the .cpp). Build with add_*(), then commit(), then intersect from any
/// number of threads. Geometry ids are dense, in order of addition, starting at 0.
///
/// A scene of at most kDirectSpheres spheres intersects them itself, in closed form
/// (sphere_intersect.h), and Embree only its meshes: Embree's traversal costs more than a few
/// sphere tests (render profile, 512^2, one or two spheres: 39-42 -> 11-12 ns a primary ray in
/// packets, 52-62 -> 17-18 ns a secondary one). The same per-ray test runs in intersect(),
/// occluded() and, vectorised over 16 rays (sphere_batch.h), in intersect_many(), so they agree
/// bit for bit on sphere hits. With more spheres, all go to Embree.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "envmap/geometry/hit.h"
#include "envmap/geometry/mesh.h"
#include "envmap/geometry/ray.h"

namespace envmap {

/// Scenes with at most this many spheres intersect them without Embree.
constexpr std::size_t kDirectSpheres = 8;

/// How a batch of rays for intersect_many() is laid out in space (it picks how Embree takes them).
enum class RayCoherence {
  Coherent,   ///< neighbours travel alike (a tile's primary rays, their first bounces)
  Scattered,  ///< directions unrelated (deep bounces, rough lobes)
};

class EmbreeScene {
 public:
  EmbreeScene();
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Adds a triangle mesh already in world space; returns its geometry id.
  std::uint32_t add_mesh(const Mesh& mesh);
  /// Adds an exact sphere (not tessellated); returns its geometry id.
  std::uint32_t add_sphere(const Vec3& center, float radius);
  /// Builds the acceleration structure; required before intersect, after the last add.
  void commit();

  /// Closest hit along the ray in (t_min, t_max), or nullopt on a miss. Thread-safe after commit.
  std::optional<Hit> intersect(const Ray& ray) const;
  /// Any hit in (t_min, t_max). Thread-safe after commit.
  bool occluded(const Ray& ray) const;
  /// Closest hits of `count` rays at once; hits[k] is nullopt for a miss. Thread-safe after
  /// commit; no heap allocation. The direct spheres are tested for 16 consecutive rays at a time,
  /// vectorised (sphere_batch.h: intersect()'s bits). Meshes: Coherent rays (neighbouring pixels'
  /// primary or first reflected rays) go to Embree in packets of 16 (measured 2.7x the throughput
  /// of calling intersect() per ray on coherent primary rays, 1.9x on reflected rays); Scattered
  /// ones one by one, as intersect() does, for Embree traverses a scattered packet slower than its
  /// rays alone. Embree's packets give its meshes intersect()'s bits (tests). The same rays in the
  /// same order always give bit-identical results.
  void intersect_many(const Ray* rays, std::optional<Hit>* hits, std::size_t count,
                      RayCoherence coherence = RayCoherence::Coherent) const;

  std::uint32_t geometry_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace envmap
