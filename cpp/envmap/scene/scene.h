#pragma once
/// A scene: objects (geometry + material + role + transform), one Light and an environment map
/// at infinity, plus the Embree scenes built from them.
///
/// Every object remembers the description it was made from (its ObjectSource, in object space)
/// and its world_from_object transform, so a scene can be written back out (scene_file.h).
/// Object ids are dense, in order of addition, from 0, and equal the Embree geometry ids.
/// Transforms compose like glTranslate/glRotate/glScale (core/transform.h); a sphere's transform
/// must be a similarity (rotation, uniform scale, translation) so it stays a sphere.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/environment/environment_map.h"
#include "envmap/geometry/mesh.h"
#include "envmap/material/material.h"

namespace envmap {

class EmbreeScene;

/// An exact sphere (object space).
struct SphereSource {
  Vec3 center{0.0f};
  float radius = 1.0f;
};
/// A mesh given inline (object space).
/// Without normals, it gets with_crease_normals(mesh, crease_angle) (degrees; 0 = flat).
struct MeshSource {
  Mesh mesh;
  float crease_angle = kDefaultCreaseAngle;
};
/// A mesh file read by geometry/mesh_io.h (OBJ, PLY, STL, glTF); `path` as given by the caller.
/// A file without normals gets crease-angle normals, as MeshSource.
struct MeshFileSource {
  std::string path;
  float crease_angle = kDefaultCreaseAngle;
};
/// A torus around the y axis centred at the origin, as geometry/shapes.h's make_torus.
struct TorusSource {
  float major_radius = 1.0f;
  float minor_radius = 0.25f;
};
/// The axis-aligned box [min, max] (min < max on every axis), hard per-face normals.
struct BoxSource {
  Vec3 min{-1.0f};
  Vec3 max{1.0f};
};
/// A rectangle centred at the origin with normal +y: size.x along +x, size.y along -z, split into
/// divisions x divisions quads (>= 1; more vertices help per-vertex lighting). uv = (0, 0) at
/// (-size.x/2, 0, +size.y/2) (geometry/shapes.h make_plane).
struct PlaneSource {
  Vec2 size{2.0f};
  int divisions = 1;
};
/// Newell's Utah teapot, y up, tessellated at `level` (geometry/teapot.h).
struct TeapotSource {
  int level = 8;
};
using ObjectSource =
    std::variant<SphereSource, MeshSource, MeshFileSource, TorusSource, BoxSource, PlaneSource, TeapotSource>;

/// Object types by variant index (scene files' "type").
inline constexpr NameTable<std::size_t, 7> kObjectTypeNames{
    "object type",
    {{{"sphere", 0}, {"mesh", 1}, {"mesh_file", 2}, {"torus", 3}, {"box", 4}, {"plane", 5}, {"teapot", 6}}}};
static_assert(kObjectTypeNames.size() == std::variant_size_v<ObjectSource>);

/// kObjectTypeNames' name of the source's type: "sphere" | "mesh" | "mesh_file" | ...
inline const char* source_kind(const ObjectSource& source) { return kObjectTypeNames.name(source.index()); }

/// Sphere resolution in the fixed-function mode, which needs vertices: a UV sphere of this many
/// slices (around y) and stacks (pole to pole), with exact sphere normals at the vertices.
constexpr int kFixedFunctionSphereSlices = 64;
constexpr int kFixedFunctionSphereStacks = 32;
/// Tessellation of the torus (segments around its axis, around the tube), geometry/shapes.h.
constexpr int kTorusMajorSegments = 96;
constexpr int kTorusMinorSegments = 48;

struct SceneObject {
  std::uint32_t id = 0;
  ObjectSource source;
  Material material;
  Role role = Role::Object;
  Mat4 world_from_object{1.0f};
  Mat4 object_from_world{1.0f};
  /// World-space triangles with unit per-vertex normals (smooth shading); for a sphere, its
  /// fixed-function tessellation (the envmap mode intersects the exact sphere instead).
  Mesh mesh;
  /// Object-space bounding box of the geometry (the range of the cylindrical and cubic
  /// texture mappings: cylindrical v spans [lower.z, upper.z]).
  Vec3 object_lower{0.0f};
  Vec3 object_upper{0.0f};
  /// World-space centre and radius, for spheres only.
  bool is_sphere = false;
  Vec3 center{0.0f};
  float radius = 0.0f;
};

class Scene {
 public:
  /// Throws InvalidArgument if `environment` is null.
  explicit Scene(std::shared_ptr<const EnvironmentMap> environment);
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  /// Copies the objects, light and (shared) environment; Embree scenes are rebuilt on demand.
  Scene(const Scene& other);
  Scene& operator=(const Scene& other);

  /// Each add_* validates its arguments (InvalidArgument naming the argument: radius > 0 and
  /// finite, a finite invertible transform, a valid material, ...), appends one object and
  /// returns its id. Not thread-safe; don't add while another thread renders this scene.
  std::uint32_t add(ObjectSource source, Material material, Role role = Role::Object,
                    const Mat4& world_from_object = Mat4(1.0f));
  std::uint32_t add_sphere(const Vec3& center, float radius, Material material, Role role = Role::Object,
                           const Mat4& world_from_object = Mat4(1.0f));
  /// The mesh is validated; vertex normals are computed (area-weighted) when it has none.
  /// A mesh without normals gets crease-angle normals (`crease_angle` degrees: 0 flat facets,
  /// 180 smooth); InvalidArgument for a negative or non-finite angle.
  std::uint32_t add_mesh(Mesh object_space, Material material, Role role = Role::Object,
                         const Mat4& world_from_object = Mat4(1.0f), float crease_angle = kDefaultCreaseAngle);
  /// Throws FileNotFound / IoError (from mesh_io) for a missing or unreadable file.
  std::uint32_t add_mesh_file(const std::string& path, Material material, Role role = Role::Object,
                              const Mat4& world_from_object = Mat4(1.0f),
                              float crease_angle = kDefaultCreaseAngle);
  std::uint32_t add_torus(float major_radius, float minor_radius, Material material, Role role = Role::Object,
                          const Mat4& world_from_object = Mat4(1.0f));
  std::uint32_t add_box(const Vec3& min, const Vec3& max, Material material, Role role = Role::Object,
                        const Mat4& world_from_object = Mat4(1.0f));
  std::uint32_t add_plane(const Vec2& size, int divisions, Material material, Role role = Role::Object,
                          const Mat4& world_from_object = Mat4(1.0f));
  /// level in [1, 64].
  std::uint32_t add_teapot(int level, Material material, Role role = Role::Object,
                           const Mat4& world_from_object = Mat4(1.0f));

  const std::vector<SceneObject>& objects() const { return m_objects; }
  /// Throws InvalidArgument for an unknown id.
  const SceneObject& object(std::uint32_t id) const;
  /// Replaces an object's material (validated); Embree scenes stay valid.
  void set_material(std::uint32_t id, Material material);

  const Light& light() const { return m_light; }
  void set_light(const Light& light);  ///< validated

  const std::shared_ptr<const EnvironmentMap>& environment() const { return m_environment; }
  void set_environment(std::shared_ptr<const EnvironmentMap> environment);  ///< throws if null

  /// The committed Embree scene of all objects (geometry id = object id): with exact spheres
  /// (tessellate_spheres = false, the envmap mode) or with spheres as their fixed-function
  /// tessellation (true). Built lazily on first use, once, thread-safely (concurrent callers
  /// wait for one build); rebuilt after objects change. Throws InvalidArgument for an empty
  /// scene. The reference stays valid until the scene's objects change or it is destroyed.
  const EmbreeScene& embree_scene(bool tessellate_spheres = false) const;

  /// Marks the scene as read by a job (a render) for the guard's lifetime. While any guard
  /// lives, the mutating calls (add*, set_material, set_light, set_environment) throw Error
  /// instead of racing the job (front ends that release the GIL take one before releasing it).
  class InUse {
   public:
    explicit InUse(const Scene& scene);
    ~InUse();
    InUse(const InUse&) = delete;
    InUse& operator=(const InUse&) = delete;

   private:
    std::shared_ptr<std::atomic<int>> m_count;
  };

 private:
  struct Cache;
  void check_mutable(const char* what) const;
  std::uint32_t append(SceneObject object);

  std::vector<SceneObject> m_objects;
  Light m_light;
  std::shared_ptr<const EnvironmentMap> m_environment;
  std::unique_ptr<Cache> m_cache;
  std::shared_ptr<std::atomic<int>> m_in_use = std::make_shared<std::atomic<int>>(0);
};

}  // namespace envmap
