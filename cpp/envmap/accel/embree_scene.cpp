#include "envmap/accel/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "envmap/accel/embree_compat.h"
#include "envmap/accel/embree_device.h"
#include "envmap/accel/sphere_batch.h"
#include "envmap/accel/sphere_intersect.h"
#include "envmap/core/error.h"

namespace envmap {
namespace {

struct SceneRelease {
  void operator()(RTCScene scene) const { rtcReleaseScene(scene); }
};
struct GeometryRelease {
  void operator()(RTCGeometry geometry) const { rtcReleaseGeometry(geometry); }
};
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneRelease>;
using GeometryPtr = std::unique_ptr<RTCGeometryTy, GeometryRelease>;

// What we keep of each geometry to compute unit normals ourselves: Embree's Ng is unnormalised,
// and deriving it from our own data keeps hit.h's conventions independent of Embree's.
struct GeometryData {
  bool is_sphere = false;
  bool in_embree = false;  // attached to the Embree scene (every mesh; spheres past kDirectSpheres)
  Vec3 center{0.0f};
  float radius = 0.0f;
  std::vector<Vec3> positions;  // one padding element at the end: Embree reads 16 bytes per vertex
  std::vector<IVec3> triangles;
};

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

struct EmbreeScene::Impl {
  EmbreeDevice device;  // declared first: outlives the scene
  ScenePtr scene;
  std::vector<GeometryData> geometries;
  std::vector<DirectSphere> direct;  // empty once the spheres are in Embree
  bool embree_empty = true;          // nothing attached: Embree is not called
  bool committed = false;

  Impl() {
    scene.reset(rtcNewScene(device.get()));
    device.check("EmbreeScene: rtcNewScene");
    // Robust traversal: no misses through shared edges and vertices of closed meshes.
    rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene.get(), RTC_BUILD_QUALITY_HIGH);
    device.check("EmbreeScene: scene setup");
  }

  void attach(GeometryPtr geometry, std::uint32_t id) {
    rtcSetGeometryBuildQuality(geometry.get(), RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geometry.get());
    rtcAttachGeometryByID(scene.get(), geometry.get(), id);
    device.check("EmbreeScene: attaching geometry");
    geometries[id].in_embree = true;
    embree_empty = false;
  }  // `geometry` released here; the scene keeps its own reference

  void attach_sphere(std::uint32_t id) {
    const GeometryData& g = geometries[id];
    // RTC_GEOMETRY_TYPE_SPHERE_POINT intersects the exact sphere and reports the far root when
    // the near one is below tnear, so rays starting inside (glass) hit the inside of the surface.
    GeometryPtr geometry(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT));
    device.check("EmbreeScene::add_sphere: rtcNewGeometry");
    auto* point = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    device.check("EmbreeScene::add_sphere: buffer");
    point[0] = g.center.x, point[1] = g.center.y, point[2] = g.center.z, point[3] = g.radius;
    attach(std::move(geometry), id);
  }

  // The Hit of direct sphere `id` at ray parameter t.
  Hit sphere_hit(const Ray& ray, float t, std::uint32_t id) const { return make_hit(ray, t, id, 0, 0.0f, 0.0f, Vec3(0.0f)); }

  // The nearest direct sphere hit in [t_min, t_max], narrowing `best_t` (a miss leaves it).
  bool nearest_direct(const Ray& ray, float& best_t, std::uint32_t& best_id) const {
    bool found = false;
    Ray r = ray;
    for (const DirectSphere& s : direct) {
      float t = 0.0f;
      if (intersect_sphere(s.center, s.radius, r, t)) {
        best_t = r.t_max = t;
        best_id = s.id;
        found = true;
      }
    }
    return found;
  }

  void require_committed() const {
    if (!committed)
      throw Error("EmbreeScene: intersect/occluded called before commit() (or after a later add_*)");
  }

  static RTCRayHit make_rayhit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray.org_x = ray.origin.x, rh.ray.org_y = ray.origin.y, rh.ray.org_z = ray.origin.z;
    rh.ray.dir_x = ray.direction.x, rh.ray.dir_y = ray.direction.y, rh.ray.dir_z = ray.direction.z;
    rh.ray.tnear = ray.t_min;
    rh.ray.tfar = ray.t_max;
    rh.ray.time = 0.0f;
    rh.ray.mask = std::numeric_limits<unsigned>::max();
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
  }

  // A sphere's hit: its unit outward normal at t; primitive 0, no barycentrics.
  static Hit sphere_hit_with_normal(float t, std::uint32_t id, const Vec3& normal) {
    Hit hit;
    hit.t = t;
    hit.geometry_id = id;
    hit.primitive_id = 0;
    hit.geometric_normal = normal;
    return hit;
  }

  Hit make_hit(const Ray& ray, float t, unsigned geom_id, unsigned prim_id, float u, float v,
               const Vec3& embree_ng) const {
    const GeometryData& g = geometries[geom_id];
    if (g.is_sphere) return sphere_hit_with_normal(t, geom_id, sphere_normal(g.center, ray.origin, ray.direction, t));
    Hit hit;
    hit.t = t;
    hit.geometry_id = geom_id;
    hit.primitive_id = prim_id;
    hit.barycentric = Vec2(u, v);
    const IVec3 tri = g.triangles[prim_id];
    const Vec3 p0 = g.positions[tri.x];
    const Vec3 n = glm::cross(g.positions[tri.y] - p0, g.positions[tri.z] - p0);
    const float len = glm::length(n);
    // Embree does not report zero-area triangles; the fallback only guards against underflow.
    hit.geometric_normal = len > 0.0f ? n / len : glm::normalize(embree_ng);
    return hit;
  }
};

EmbreeScene::EmbreeScene() : m_impl(std::make_unique<Impl>()) {}
EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

std::uint32_t EmbreeScene::add_mesh(const Mesh& mesh) {
  validate(mesh, "EmbreeScene::add_mesh");
  Impl& impl = *m_impl;
  GeometryData data;
  data.positions.reserve(mesh.positions.size() + 1);
  data.positions.assign(mesh.positions.begin(), mesh.positions.end());
  data.positions.push_back(Vec3(0.0f));
  data.triangles = mesh.triangles;
  const auto id = static_cast<std::uint32_t>(impl.geometries.size());
  // Owned before Embree sees the shared buffers, so they stay valid even if attaching fails.
  impl.geometries.push_back(std::move(data));
  impl.committed = false;
  const GeometryData& owned = impl.geometries.back();

  GeometryPtr geometry(rtcNewGeometry(impl.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  impl.device.check("EmbreeScene::add_mesh: rtcNewGeometry");
  // Shared buffers point into the owned copy's vectors, whose storage stays put when `geometries`
  // grows (moving a GeometryData keeps its vectors' buffers).
  rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             owned.positions.data(), 0, sizeof(Vec3), mesh.positions.size());
  rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             owned.triangles.data(), 0, sizeof(IVec3), owned.triangles.size());
  impl.device.check("EmbreeScene::add_mesh: buffers");
  impl.attach(std::move(geometry), id);
  return id;
}

std::uint32_t EmbreeScene::add_sphere(const Vec3& center, float radius) {
  if (!finite(center) || !(radius > 0.0f) || !std::isfinite(radius)) {
    throw InvalidArgument(
        concat("EmbreeScene::add_sphere: expected a finite center and a finite radius > 0, got center (",
               center.x, ", ", center.y, ", ", center.z, ") radius ", radius));
  }
  Impl& impl = *m_impl;
  GeometryData data;
  data.is_sphere = true;
  data.center = center;
  data.radius = radius;
  const auto id = static_cast<std::uint32_t>(impl.geometries.size());
  impl.geometries.push_back(std::move(data));
  impl.committed = false;
  return id;  // intersected directly or attached to Embree at commit()
}

void EmbreeScene::commit() {
  Impl& impl = *m_impl;
  std::size_t spheres = 0;
  for (const GeometryData& g : impl.geometries) spheres += g.is_sphere;
  impl.direct.clear();
  for (std::uint32_t id = 0; id < impl.geometries.size(); ++id) {
    const GeometryData& g = impl.geometries[id];
    if (!g.is_sphere || g.in_embree) continue;
    if (spheres <= kDirectSpheres) {
      impl.direct.push_back({g.center, g.radius, id});
    } else {
      impl.attach_sphere(id);
    }
  }
  rtcCommitScene(impl.scene.get());
  impl.device.check("EmbreeScene::commit");
  impl.committed = true;
}

std::optional<Hit> EmbreeScene::intersect(const Ray& ray) const {
  const Impl& impl = *m_impl;
  impl.require_committed();
  float t = ray.t_max;
  std::uint32_t id = 0;
  const bool sphere = impl.nearest_direct(ray, t, id);
  if (!impl.embree_empty) {
    RTCRayHit rh = Impl::make_rayhit(ray);
    rh.ray.tfar = t;  // only what is nearer than the nearest direct sphere
    embree::intersect1(impl.scene.get(), rh);
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
      return impl.make_hit(ray, rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                           Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
  }
  if (!sphere) return std::nullopt;
  return impl.sphere_hit(ray, t, id);
}

bool EmbreeScene::occluded(const Ray& ray) const {
  const Impl& impl = *m_impl;
  impl.require_committed();
  for (const DirectSphere& s : impl.direct) {
    float t = 0.0f;
    if (intersect_sphere(s.center, s.radius, ray, t)) return true;
  }
  if (impl.embree_empty) return false;
  RTCRayHit rh = Impl::make_rayhit(ray);
  embree::occluded1(impl.scene.get(), rh.ray);
  return rh.ray.tfar == -std::numeric_limits<float>::infinity();
}

void EmbreeScene::intersect_many(const Ray* rays, std::optional<Hit>* hits, std::size_t count,
                                 RayCoherence coherence) const {
  const Impl& impl = *m_impl;
  impl.require_committed();
  const DirectSphere* spheres = impl.direct.data();
  const std::size_t sphere_count = impl.direct.size();
  // Lanes of a batch: Embree's packet width (its ray arrays are the sphere test's inputs).
  constexpr std::size_t kLanes = 16;
  for (std::size_t base = 0; base < count; base += kLanes) {
    const std::size_t n = std::min(kLanes, count - base);
    RTCRayHit16 rh;
    alignas(64) int valid[kLanes];  // Embree requires the mask, like the packet, 64-byte aligned
    float nx[kLanes], ny[kLanes], nz[kLanes];
    std::uint32_t sphere_id[kLanes], sphere[kLanes];
    for (std::size_t k = 0; k < kLanes; ++k) {
      const Ray& r = rays[base + std::min(k, n - 1)];  // inactive lanes copy a real ray: no garbage
      rh.ray.org_x[k] = r.origin.x, rh.ray.org_y[k] = r.origin.y, rh.ray.org_z[k] = r.origin.z;
      rh.ray.dir_x[k] = r.direction.x, rh.ray.dir_y[k] = r.direction.y, rh.ray.dir_z[k] = r.direction.z;
      rh.ray.tnear[k] = r.t_min, rh.ray.tfar[k] = r.t_max;
    }
    if (!impl.embree_empty && coherence == RayCoherence::Coherent) {  // the rest of Embree's packet
      for (std::size_t k = 0; k < kLanes; ++k) {
        valid[k] = k < n ? -1 : 0;
        rh.ray.time[k] = 0.0f;
        rh.ray.mask[k] = std::numeric_limits<unsigned>::max(), rh.ray.id[k] = 0, rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
    }
    // The direct spheres narrow tfar: Embree then looks only nearer than the nearest of them.
    const RayArrays lanes{rh.ray.org_x, rh.ray.org_y, rh.ray.org_z, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z,
                          rh.ray.tnear};
    nearest_spheres(spheres, sphere_count, lanes, kLanes, SphereHits{rh.ray.tfar, sphere_id, sphere, nx, ny, nz});
    if (!impl.embree_empty) {
      if (coherence == RayCoherence::Coherent) {
        embree::intersect16(valid, impl.scene.get(), rh);
      } else {  // intersect()'s Embree call, ray by ray
        for (std::size_t k = 0; k < n; ++k) {
          RTCRayHit one = Impl::make_rayhit(rays[base + k]);
          one.ray.tfar = rh.ray.tfar[k];
          embree::intersect1(impl.scene.get(), one);
          rh.ray.tfar[k] = one.ray.tfar, rh.hit.geomID[k] = one.hit.geomID, rh.hit.primID[k] = one.hit.primID;
          rh.hit.u[k] = one.hit.u, rh.hit.v[k] = one.hit.v;
          rh.hit.Ng_x[k] = one.hit.Ng_x, rh.hit.Ng_y[k] = one.hit.Ng_y, rh.hit.Ng_z[k] = one.hit.Ng_z;
        }
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      std::optional<Hit>& out = hits[base + k];
      if (!impl.embree_empty && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
        out = impl.make_hit(rays[base + k], rh.ray.tfar[k], rh.hit.geomID[k], rh.hit.primID[k], rh.hit.u[k],
                            rh.hit.v[k], Vec3(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
      } else if (sphere[k]) {  // make_hit()'s sphere hit, its normal from the batch
        out = Impl::sphere_hit_with_normal(rh.ray.tfar[k], sphere_id[k], Vec3(nx[k], ny[k], nz[k]));
      } else {
        out.reset();
      }
    }
  }
}

std::uint32_t EmbreeScene::geometry_count() const {
  return static_cast<std::uint32_t>(m_impl->geometries.size());
}

}  // namespace envmap
