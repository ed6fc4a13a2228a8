#include "envmap/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/geometry/mesh_io.h"
#include "envmap/geometry/shapes.h"
#include "envmap/geometry/teapot.h"

namespace envmap {

// The Embree scenes, built on first use under the mutex. Replaced wholesale whenever the
// objects change, so a build never sees a half-modified scene.
struct Scene::Cache {
  std::mutex mutex;
  std::unique_ptr<EmbreeScene> exact;
  std::unique_ptr<EmbreeScene> tessellated;
};

namespace {

bool finite(const Mat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

void check_transform(const Mat4& m) {
  if (!finite(m)) throw InvalidArgument("transform must be a finite 4x4 matrix");
  if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) {
    throw InvalidArgument("transform must be affine (last row 0 0 0 1)");
  }
  const double det = glm::determinant(Mat3(m));
  if (!(std::abs(det) > 1e-12))
    throw InvalidArgument(concat("transform is singular (determinant ", det, ")"));
}

// The uniform scale of a similarity transform; InvalidArgument if the transform is not one
// (relative tolerance 1e-4: float round-off of composed rotations stays far below it).
float similarity_scale(const Mat4& m) {
  const Mat3 l(m);
  const float s = glm::length(l[0]);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const float expected = a == b ? s * s : 0.0f;
      if (std::abs(glm::dot(l[a], l[b]) - expected) > 1e-4f * s * s) {
        throw InvalidArgument(
            "a sphere's transform must be a similarity (rotation, uniform scale, translation); use a mesh "
            "for ellipsoids");
      }
    }
  }
  return s;
}

void check_positive(float value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0f))
    throw InvalidArgument(concat(what, " must be finite and > 0, got ", value));
}

// The object-space triangle mesh of a source (a sphere's is its fixed-function tessellation).
struct SourceMesh {
  Mesh operator()(const SphereSource& s) const {
    check_positive(s.radius, "sphere radius");
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(s.center[k])) throw InvalidArgument("sphere center must be finite");
    }
    return transformed(make_uv_sphere(s.radius, kFixedFunctionSphereSlices, kFixedFunctionSphereStacks),
                       translate(s.center));
  }
  Mesh operator()(const MeshSource& s) const {
    if (!s.mesh.normals.empty()) return s.mesh;
    validate(s.mesh, "mesh");  // before with_crease_normals reads its indices
    return with_crease_normals(s.mesh, s.crease_angle);
  }
  Mesh operator()(const MeshFileSource& s) const {
    bool had_normals = false;
    Mesh mesh = load_mesh(s.path, &had_normals);
    if (had_normals) return mesh;
    mesh.normals.clear();  // load_mesh's smooth ones
    return with_crease_normals(mesh, s.crease_angle);
  }
  Mesh operator()(const TorusSource& s) const {
    check_positive(s.minor_radius, "torus minor_radius");
    check_positive(s.major_radius, "torus major_radius");
    if (!(s.minor_radius < s.major_radius)) {
      throw InvalidArgument(
          concat("torus minor_radius (", s.minor_radius, ") must be < major_radius (", s.major_radius, ")"));
    }
    return make_torus(s.major_radius, s.minor_radius, kTorusMajorSegments, kTorusMinorSegments);
  }
  Mesh operator()(const BoxSource& s) const {
    for (int k = 0; k < 3; ++k) {
      if (!(std::isfinite(s.min[k]) && std::isfinite(s.max[k]) && s.min[k] < s.max[k])) {
        throw InvalidArgument(concat("box min must be < max on every axis, got min (", s.min.x, ", ", s.min.y,
                                     ", ", s.min.z, ") max (", s.max.x, ", ", s.max.y, ", ", s.max.z, ")"));
      }
    }
    return make_box(s.min, s.max);
  }
  Mesh operator()(const PlaneSource& s) const {
    check_positive(s.size.x, "plane size[0]");
    check_positive(s.size.y, "plane size[1]");
    if (s.divisions < 1 || s.divisions > 4096) {
      throw InvalidArgument(concat("plane divisions must be in [1, 4096], got ", s.divisions));
    }
    return make_plane(Vec3(0.0f), Vec3(0.0f, 1.0f, 0.0f), s.size, s.divisions);
  }
  Mesh operator()(const TeapotSource& s) const {
    if (s.level < 1 || s.level > 64)
      throw InvalidArgument(concat("teapot level must be in [1, 64], got ", s.level));
    return make_teapot(s.level);
  }
};

}  // namespace

Scene::Scene(std::shared_ptr<const EnvironmentMap> environment) : m_cache(std::make_unique<Cache>()) {
  set_environment(std::move(environment));
}
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::Scene(const Scene& other)
    : m_objects(other.m_objects),
      m_light(other.m_light),
      m_environment(other.m_environment),
      m_cache(std::make_unique<Cache>()) {}
Scene& Scene::operator=(const Scene& other) {
  if (this != &other) *this = Scene(other);
  return *this;
}

Scene::InUse::InUse(const Scene& scene) : m_count(scene.m_in_use) { m_count->fetch_add(1); }
Scene::InUse::~InUse() { m_count->fetch_sub(1); }

void Scene::check_mutable(const char* what) const {
  if (m_in_use->load() > 0) throw Error(concat("cannot ", what, " while the scene is being rendered"));
}

std::uint32_t Scene::add(ObjectSource source, Material material, Role role, const Mat4& world_from_object) {
  check_mutable("add an object");
  validate(material);
  check_transform(world_from_object);
  Mesh object_mesh = std::visit(SourceMesh{}, source);
  validate(object_mesh, source_kind(source));
  if (object_mesh.normals.empty()) object_mesh.normals = compute_vertex_normals(object_mesh);

  SceneObject object;
  object.role = role;
  object.material = std::move(material);
  object.world_from_object = world_from_object;
  object.object_from_world = glm::inverse(world_from_object);
  object.object_lower = object.object_upper = object_mesh.positions.front();
  for (const Vec3& p : object_mesh.positions) {
    object.object_lower = glm::min(object.object_lower, p);
    object.object_upper = glm::max(object.object_upper, p);
  }
  if (const auto* sphere = std::get_if<SphereSource>(&source)) {
    object.is_sphere = true;
    object.center = transform_point(world_from_object, sphere->center);
    object.radius = sphere->radius * similarity_scale(world_from_object);
    object.object_lower = sphere->center - Vec3(sphere->radius);
    object.object_upper = sphere->center + Vec3(sphere->radius);
  }
  object.mesh = transformed(object_mesh, world_from_object);
  object.source = std::move(source);
  return append(std::move(object));
}

std::uint32_t Scene::append(SceneObject object) {
  object.id = std::uint32_t(m_objects.size());
  m_objects.push_back(std::move(object));
  m_cache = std::make_unique<Cache>();
  return m_objects.back().id;
}

std::uint32_t Scene::add_sphere(const Vec3& center, float radius, Material material, Role role,
                                const Mat4& m) {
  return add(SphereSource{center, radius}, std::move(material), role, m);
}
std::uint32_t Scene::add_mesh(Mesh object_space, Material material, Role role, const Mat4& m,
                              float crease_angle) {
  return add(MeshSource{std::move(object_space), crease_angle}, std::move(material), role, m);
}
std::uint32_t Scene::add_mesh_file(const std::string& path, Material material, Role role, const Mat4& m,
                                   float crease_angle) {
  return add(MeshFileSource{path, crease_angle}, std::move(material), role, m);
}
std::uint32_t Scene::add_torus(float major_radius, float minor_radius, Material material, Role role,
                               const Mat4& m) {
  return add(TorusSource{major_radius, minor_radius}, std::move(material), role, m);
}
std::uint32_t Scene::add_box(const Vec3& min, const Vec3& max, Material material, Role role, const Mat4& m) {
  return add(BoxSource{min, max}, std::move(material), role, m);
}
std::uint32_t Scene::add_plane(const Vec2& size, int divisions, Material material, Role role, const Mat4& m) {
  return add(PlaneSource{size, divisions}, std::move(material), role, m);
}
std::uint32_t Scene::add_teapot(int level, Material material, Role role, const Mat4& m) {
  return add(TeapotSource{level}, std::move(material), role, m);
}

const SceneObject& Scene::object(std::uint32_t id) const {
  if (id >= m_objects.size()) {
    throw InvalidArgument(
        concat("unknown object id ", id, " (the scene has ", m_objects.size(), " objects)"));
  }
  return m_objects[id];
}

void Scene::set_material(std::uint32_t id, Material material) {
  check_mutable("change a material");
  object(id);  // range check
  validate(material);
  m_objects[id].material = std::move(material);
}

void Scene::set_light(const Light& light) {
  check_mutable("change the light");
  validate(light);
  m_light = light;
}

void Scene::set_environment(std::shared_ptr<const EnvironmentMap> environment) {
  check_mutable("change the environment");
  if (!environment) throw InvalidArgument("scene environment must not be null");
  m_environment = std::move(environment);
}

const EmbreeScene& Scene::embree_scene(bool tessellate_spheres) const {
  if (m_objects.empty()) throw InvalidArgument("the scene has no objects to render");
  // Without spheres both variants are the same geometry: build one.
  const bool any_sphere =
      std::any_of(m_objects.begin(), m_objects.end(), [](const SceneObject& o) { return o.is_sphere; });
  if (!any_sphere) tessellate_spheres = false;
  std::lock_guard<std::mutex> lock(m_cache->mutex);
  std::unique_ptr<EmbreeScene>& slot = tessellate_spheres ? m_cache->tessellated : m_cache->exact;
  if (!slot) {
    auto built = std::make_unique<EmbreeScene>();
    for (const SceneObject& object : m_objects) {
      const std::uint32_t id = object.is_sphere && !tessellate_spheres
                                   ? built->add_sphere(object.center, object.radius)
                                   : built->add_mesh(object.mesh);
      if (id != object.id) throw Error(concat("Embree geometry id ", id, " != object id ", object.id));
    }
    built->commit();
    slot = std::move(built);
  }
  return *slot;
}

}  // namespace envmap
