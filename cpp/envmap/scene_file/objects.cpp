// Objects: shapes, inline meshes, mesh files and transforms; parse and write (parts.h).
#include <cstddef>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "envmap/core/transform.h"
#include "envmap/scene_file/parts.h"

namespace envmap::scene_file {

// Steps compose like calls on the OpenGL matrix stack: the first step is outermost.
Mat4 parse_transform(const Node& node) {
  Mat4 world_from_object(1.0f);
  const std::size_t count =
      node.array(0, "an array of {\"translate\"|\"rotate\"|\"scale\"|\"matrix\": ...} steps");
  for (std::size_t k = 0; k < count; ++k) {
    const Node step = node[k];
    if (!step.json().is_object() || step.json().size() != 1) {
      step.expected("an object with exactly one of \"translate\", \"rotate\", \"scale\", \"matrix\"");
    }
    const std::string key = step.json().begin().key();
    step.object({"translate", "rotate", "scale", "matrix"});
    const Node value = step[key];
    Mat4 m(1.0f);
    if (key == "translate") {
      m = translate(value.vec3());
    } else if (key == "scale") {
      m = scale(value.vec3());
    } else if (key == "rotate") {
      const Vec4 r = value.vector<4>();
      m = value.checked([&] { return rotate(double(r[0]), Vec3(r[1], r[2], r[3])); });
    } else {
      if (!value.json().is_array() || value.json().size() != 16)
        value.expected("an array of 16 numbers (row-major)");
      for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) m[col][row] = value[std::size_t(4 * row + col)].real();
      }
      if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) {
        value.fail("expected an affine matrix: the last row must be [0, 0, 0, 1]");
      }
    }
    world_from_object = world_from_object * m;
  }
  return world_from_object;
}

// Written as one row-major matrix (or no step for the identity).
OutJson transform_json(const Mat4& world_from_object) {
  OutJson steps = OutJson::array();
  if (world_from_object != Mat4(1.0f)) {
    OutJson matrix = OutJson::array();
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) matrix.push_back(world_from_object[col][row]);
    }
    steps.push_back({{"matrix", matrix}});
  }
  return steps;
}

namespace {

Mesh parse_inline_mesh(const Node& node) {
  Mesh mesh;
  const Node vertices = node["vertices"], indices = node["indices"];
  const std::size_t vertex_count = vertices.array(3, "an array of at least 3 [x, y, z] vertices");
  for (std::size_t k = 0; k < vertex_count; ++k) mesh.positions.push_back(vertices[k].vec3());
  const std::size_t triangle_count = indices.array(1, "an array of at least 1 [i, j, k] triangle");
  for (std::size_t k = 0; k < triangle_count; ++k) {
    const Node triangle = indices[k];
    if (!triangle.json().is_array() || triangle.json().size() != 3)
      triangle.expected("an array of 3 vertex indices");
    IVec3 t;
    for (int c = 0; c < 3; ++c) t[c] = triangle[std::size_t(c)].integer(0, int(vertex_count) - 1);
    mesh.triangles.push_back(t);
  }
  if (node.has("normals")) {
    const Node normals = node["normals"];
    if (normals.array() != vertex_count)
      normals.expected(concat("an array of ", vertex_count, " normals (one per vertex)"));
    for (std::size_t k = 0; k < vertex_count; ++k) mesh.normals.push_back(normals[k].vec3());
  }
  if (node.has("uvs")) {
    const Node uvs = node["uvs"];
    if (uvs.array() != vertex_count)
      uvs.expected(concat("an array of ", vertex_count, " [u, v] (one per vertex)"));
    for (std::size_t k = 0; k < vertex_count; ++k) mesh.uvs.push_back(uvs[k].vector<2>());
  }
  return mesh;
}

void write_inline_mesh(const Mesh& mesh, OutJson& j) {
  OutJson vertices = OutJson::array(), indices = OutJson::array();
  for (const Vec3& p : mesh.positions) vertices.push_back(out(p));
  for (const IVec3& t : mesh.triangles) indices.push_back({t.x, t.y, t.z});
  j["vertices"] = vertices, j["indices"] = indices;
  if (!mesh.normals.empty()) {
    j["normals"] = OutJson::array();
    for (const Vec3& n : mesh.normals) j["normals"].push_back(out(n));
  }
  if (!mesh.uvs.empty()) {
    j["uvs"] = OutJson::array();
    for (const Vec2& uv : mesh.uvs) j["uvs"].push_back(out(uv));
  }
}

// "crease_angle" of a mesh or mesh_file: degrees in [0, 180] (default 60) for meshes without normals.
float crease_angle(const Node& node) {
  return node.has("crease_angle") ? float(node["crease_angle"].number(0.0, 180.0, false, "degrees in [0, 180]"))
                                  : kDefaultCreaseAngle;
}

}  // namespace

void parse_object(const Node& node, Scene& scene) {
  if (!node.json().is_object()) node.expected("an object");
  const std::string type = node["type"].name(kObjectTypeNames.names(), kObjectTypeNames.what());
  Names keys{"type", "material", "role", "transform"};
  Names required{"material"};
  const auto add = [&](std::initializer_list<const char*> own,
                       std::initializer_list<const char*> own_required) {
    keys.insert(keys.end(), own.begin(), own.end());
    required.insert(required.end(), own_required.begin(), own_required.end());
  };
  if (type == "sphere") add({"center", "radius"}, {"radius"});
  if (type == "mesh") add({"vertices", "indices", "normals", "uvs", "crease_angle"}, {"vertices", "indices"});
  if (type == "mesh_file") add({"path", "crease_angle"}, {"path"});
  if (type == "torus") add({"major_radius", "minor_radius"}, {"major_radius", "minor_radius"});
  if (type == "box") add({"min", "max"}, {"min", "max"});
  if (type == "plane") add({"size", "divisions"}, {"size"});
  if (type == "teapot") add({"level"}, {});
  node.object(keys, required);

  Material material = parse_material(node["material"]);
  const Role role = node.has("role") ? node["role"].choice(kRoleNames) : Role::Object;
  const Mat4 world_from_object = node.has("transform") ? parse_transform(node["transform"]) : Mat4(1.0f);
  ObjectSource source;
  if (type == "sphere") {
    source = SphereSource{node.has("center") ? node["center"].vec3() : Vec3(0.0f), node["radius"].positive()};
  } else if (type == "mesh") {
    source = MeshSource{parse_inline_mesh(node), crease_angle(node)};
  } else if (type == "mesh_file") {
    source = MeshFileSource{node["path"].existing_file(), crease_angle(node)};
  } else if (type == "torus") {
    source = TorusSource{node["major_radius"].positive(), node["minor_radius"].positive()};
  } else if (type == "box") {
    const Vec3 lo = node["min"].vec3(), hi = node["max"].vec3();
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
      node["max"].expected("a corner above \"min\" on every axis");
    source = BoxSource{lo, hi};
  } else if (type == "plane") {
    const Vec2 size = node["size"].vector<2>();
    if (!(size.x > 0 && size.y > 0)) node["size"].expected("an array of 2 numbers > 0");
    source = PlaneSource{size, node.has("divisions") ? node["divisions"].integer(1, 4096) : 1};
  } else {
    source = TeapotSource{node.has("level") ? node["level"].integer(1, 64) : 8};
  }
  node.checked([&] { return scene.add(std::move(source), std::move(material), role, world_from_object); });
}

OutJson object_json(const SceneObject& object, const WriteContext& context) {
  OutJson j{{"type", source_kind(object.source)}};
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, SphereSource>) j["center"] = out(s.center), j["radius"] = s.radius;
        if constexpr (std::is_same_v<S, MeshFileSource>)
          j["path"] = context.relative(s.path), j["crease_angle"] = s.crease_angle;
        if constexpr (std::is_same_v<S, TorusSource>)
          j["major_radius"] = s.major_radius, j["minor_radius"] = s.minor_radius;
        if constexpr (std::is_same_v<S, BoxSource>) j["min"] = out(s.min), j["max"] = out(s.max);
        if constexpr (std::is_same_v<S, PlaneSource>) j["size"] = out(s.size), j["divisions"] = s.divisions;
        if constexpr (std::is_same_v<S, TeapotSource>) j["level"] = s.level;
        if constexpr (std::is_same_v<S, MeshSource>) write_inline_mesh(s.mesh, j), j["crease_angle"] = s.crease_angle;
      },
      object.source);
  j["material"] = material_json(object.material, object.id, context);
  j["role"] = role_name(object.role);
  j["transform"] = transform_json(object.world_from_object);
  return j;
}

}  // namespace envmap::scene_file
