// Scene files. Reading walks the JSON with a Node that knows its JSON pointer, so every error
// names the file and the field; writing builds the canonical form field by field.
#include "envmap/scene_file/scene_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/map_io.h"
#include "envmap/image/image_io.h"
#include "envmap/probe/capture.h"

namespace envmap {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;
// Written with float numbers, so a float field prints as its shortest float form ("0.1", not
// "0.10000000149011612") and reads back to the same float.
using OutJson = nlohmann::basic_json<nlohmann::ordered_map, std::vector, std::string, bool, std::int64_t,
                                     std::uint64_t, float>;
using Names = std::vector<std::string>;

const Names kTopKeys{"$schema", "camera", "environment", "light", "objects", "probe", "render"};
const Names kParallaxNames{"none", "box", "sphere"};
const Names kBuiltins{"sky", "axes"};
const Names kFileLayouts{"auto", "latlong", "cross", "vcross", "strip", "faces", "sphere"};
const Names kBuiltinLayouts{"latlong", "cube", "sphere"};
const Names kTextureLayouts{"latlong", "sphere"};
const Names kObjectTypes{"sphere", "mesh", "mesh_file", "torus", "box", "plane", "teapot"};
const Names kMaterialTypes{"mirror", "glass", "phong", "diffuse", "emissive"};
const Names kRoles{"object", "environment"};
const Names kMappings{"uv", "cylindrical", "spherical", "cubic"};
const Names kTexEnvs{"modulate", "decal", "blend"};
const Names kTexGens{"none", "sphere", "reflection"};
const Names kFilters{"nearest", "bilinear", "trilinear"};

// Mode and AOV names come from options.h, so a mode or AOV added there is accepted here too
// (and the schema test notices that docs/scene.schema.json lacks it).
Names mode_names() {
  Names names;
  for (int k = 0; k < 32 && std::string(mode_name(Mode(k))) != "?"; ++k) names.push_back(mode_name(Mode(k)));
  return names;
}
Names aov_names() {
  Names names;
  for (int k = 0; k < kAovCount; ++k) names.push_back(aov_name(Aov(k)));
  return names;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] != b[j - 1]);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the valid name nearest to `name`, if it is plausibly a misspelling
// (at most a third of the longer name edited, and at least 1 edit allowed).
std::string suggestion(const std::string& name, const Names& valid) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : valid) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_distance) best = &candidate, best_distance = d;
  }
  const std::size_t allowed = std::max<std::size_t>(1, std::max(name.size(), best ? best->size() : 0) / 3);
  return best && best_distance <= allowed ? concat(" (did you mean '", *best, "'?)") : std::string();
}

std::string quoted_list(const Names& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) out += concat(k ? ", " : "", "\"", names[k], "\"");
  return out;
}

// A JSON value as an error message shows it: strings quoted, long values cut.
std::string describe(const Json& value) {
  if (value.is_object()) return "an object";
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

struct Context {
  std::string name;
  fs::path base_dir;
};

class Node {
 public:
  Node(const Json& value, std::string pointer, const Context& context)
      : m_value(&value), m_pointer(std::move(pointer)), m_context(&context) {}

  const Json& json() const { return *m_value; }
  const Context& context() const { return *m_context; }

  [[noreturn]] void fail(const std::string& message) const {
    throw InvalidArgument(concat(m_context->name, ": ", m_pointer.empty() ? "/" : m_pointer, ": ", message));
  }
  [[noreturn]] void expected(const std::string& what) const {
    fail(concat("expected ", what, ", got ", describe(*m_value)));
  }

  /// Checks that this is an object with only `allowed` keys and every `required` one.
  const Node& object(const Names& allowed, const Names& required = {}) const {
    if (!m_value->is_object()) expected("an object");
    for (const auto& item : m_value->items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
        Node(item.value(), child_pointer(item.key()), *m_context)
            .fail(concat("unknown field \"", item.key(), "\"", suggestion(item.key(), allowed),
                         "; expected one of ", quoted_list(allowed)));
      }
    }
    for (const std::string& key : required) {
      if (!has(key)) fail(concat("missing required field \"", key, "\""));
    }
    return *this;
  }
  bool has(const std::string& key) const { return m_value->is_object() && m_value->contains(key); }
  Node operator[](const std::string& key) const {
    if (!has(key)) fail(concat("missing required field \"", key, "\""));
    return Node(m_value->at(key), child_pointer(key), *m_context);
  }
  /// Checks that this is an array of at least `min_size` items; `what` describes it in errors.
  std::size_t array(std::size_t min_size = 0, const char* what = "an array") const {
    if (!m_value->is_array() || m_value->size() < min_size) expected(what);
    return m_value->size();
  }
  Node operator[](std::size_t index) const {
    return Node(m_value->at(index), concat(m_pointer, "/", index), *m_context);
  }

  double number(double lo, double hi, bool open, const char* what) const {
    const bool numeric = m_value->is_number();
    const double x = numeric ? m_value->get<double>() : 0.0;
    if (!numeric || !std::isfinite(x) || x < lo || x > hi || (open && (x == lo || x == hi))) expected(what);
    return x;
  }
  float real() const { return float(number(-kHuge, kHuge, false, "a finite number")); }
  float positive() const { return float(number(0.0, kHuge, true, "a number > 0")); }
  // As in JSON Schema, 2.0 is an integer. (A non-number becomes 0.5, which fails the test.)
  int integer(int lo, int hi) const {
    const double x = m_value->is_number() ? m_value->get<double>() : 0.5;
    if (x != std::floor(x) || x < lo || x > hi) expected(concat("an integer in [", lo, ", ", hi, "]"));
    return int(x);
  }
  bool boolean() const {
    if (!m_value->is_boolean()) expected("true or false");
    return m_value->get<bool>();
  }
  std::string string() const {
    if (!m_value->is_string()) expected("a string");
    return m_value->get<std::string>();
  }
  /// One of `names`, with the nearest one suggested otherwise.
  std::string name(const Names& names) const {
    if (!m_value->is_string()) expected(concat("one of ", quoted_list(names)));
    const std::string value = m_value->get<std::string>();
    if (std::find(names.begin(), names.end(), value) == names.end()) {
      fail(concat("expected one of ", quoted_list(names), ", got \"", value, "\"", suggestion(value, names)));
    }
    return value;
  }
  template <int N>
  glm::vec<N, float> vector(bool non_negative = false) const {
    if (!m_value->is_array() || m_value->size() != std::size_t(N)) {
      expected(concat("an array of ", N, " numbers", non_negative ? " >= 0" : ""));
    }
    glm::vec<N, float> v;
    for (int k = 0; k < N; ++k) {
      v[k] = float((*this)[std::size_t(k)].number(non_negative ? 0.0 : -kHuge, kHuge, false,
                                                  non_negative ? "a number >= 0" : "a finite number"));
    }
    return v;
  }
  Vec3 vec3() const { return vector<3>(); }
  Color color() const { return vector<3>(true); }
  /// A path to an existing file, relative to the scene file's folder; absolute and normalised.
  std::string existing_file() const {
    const std::string text = string();
    if (text.empty()) expected("a file path");
    const fs::path path = (m_context->base_dir / fs::path(text)).lexically_normal();
    std::error_code error;
    if (!fs::is_regular_file(path, error)) {
      throw FileNotFound(concat(m_context->name, ": ", m_pointer, ": file not found: ", path.string()));
    }
    return path.string();
  }

  /// Runs `parse` and re-labels an InvalidArgument / IoError it throws (e.g. from Scene or
  /// Camera validation) with this node's file and pointer.
  template <typename F>
  auto checked(F&& parse) const {
    try {
      return parse();
    } catch (const FileNotFound& e) {
      throw FileNotFound(prefixed(e.what()));
    } catch (const IoError& e) {
      throw IoError(prefixed(e.what()));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(prefixed(e.what()));
    }
  }

 private:
  static constexpr double kHuge = std::numeric_limits<double>::max();

  std::string child_pointer(const std::string& key) const {
    std::string escaped;  // RFC 6901: '~' -> "~0", '/' -> "~1"
    for (char c : key)
      escaped += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    return concat(m_pointer, "/", escaped);
  }
  std::string prefixed(const std::string& message) const {
    const std::string head = concat(m_context->name, ": ");
    return message.rfind(head, 0) == 0 ? message
                                       : concat(head, m_pointer.empty() ? "/" : m_pointer, ": ", message);
  }

  const Json* m_value;
  std::string m_pointer;
  const Context* m_context;
};

// ---- where environment maps and textures came from ----

// Maps and textures made by make_environment / make_texture, by address, so save_scene can
// write them back by reference. Weak, so the registry keeps nothing alive.
class SourceRegistry {
 public:
  void remember(const std::shared_ptr<const void>& object, const ImageSource& source) {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_entries.erase(
        std::remove_if(m_entries.begin(), m_entries.end(), [](const Entry& e) { return e.object.expired(); }),
        m_entries.end());
    m_entries.push_back({object, source});
  }
  std::optional<ImageSource> find(const void* object) const {
    std::lock_guard<std::mutex> lock(m_mutex);
    for (const Entry& entry : m_entries) {
      const auto alive = entry.object.lock();
      if (alive && alive.get() == object) return entry.source;
    }
    return std::nullopt;
  }

 private:
  struct Entry {
    std::weak_ptr<const void> object;
    ImageSource source;
  };
  mutable std::mutex m_mutex;
  std::vector<Entry> m_entries;
};

SourceRegistry& registry() {
  static SourceRegistry instance;
  return instance;
}

// ---- reading ----

ImageSource parse_image_source(const Node& node, bool texture) {
  ImageSource source;
  if (!node.json().is_object()) node.expected("an object with \"builtin\" or \"file\"");
  if (node.has("builtin")) {
    node.object({"builtin", "width", "layout"}, {"builtin"});
    source.builtin = node["builtin"].name(kBuiltins);
    if (node.has("width")) {
      source.width = node["width"].integer(8, 16384);
      if (source.width % 2) node["width"].expected("an even width (the height is width / 2)");
    }
    source.layout =
        node.has("layout") ? node["layout"].name(texture ? kTextureLayouts : kBuiltinLayouts) : "latlong";
  } else if (node.has("file")) {
    if (texture) {
      node.object({"file"}, {"file"});
      source.layout = "latlong";
    } else {
      node.object({"file", "layout", "mirror"}, {"file"});
      source.layout = node.has("layout") ? node["layout"].name(kFileLayouts) : "auto";
      source.mirror = node.has("mirror") && node["mirror"].boolean();
    }
    // A "{face}" pattern names six files, which the loader checks itself.
    source.file =
        node["file"].string().find("{face}") != std::string::npos
            ? (node.context().base_dir / fs::path(node["file"].string())).lexically_normal().string()
            : node["file"].existing_file();
  } else {
    node.object({"builtin", "file"}, {"file"});
  }
  return source;
}

Camera parse_camera(const Node& node) {
  node.object({"eye", "target", "up", "fov_y", "width", "height"}, {"eye", "target"});
  const Vec3 eye = node["eye"].vec3(), target = node["target"].vec3();
  const Vec3 up = node.has("up") ? node["up"].vec3() : Vec3(0.0f, 1.0f, 0.0f);
  const float fov_y =
      node.has("fov_y") ? float(node["fov_y"].number(0.0, 180.0, true, "a number in (0, 180)")) : 45.0f;
  const int width = node.has("width") ? node["width"].integer(1, 65536) : 512;
  const int height = node.has("height") ? node["height"].integer(1, 65536) : 512;
  return node.checked([&] { return Camera::look_at(eye, target, up, fov_y, width, height); });
}

Light parse_light(const Node& node) {
  node.object({"position", "ambient", "diffuse", "specular"});
  Light light;
  if (node.has("position")) light.position = node["position"].vec3();
  if (node.has("ambient")) light.ambient = node["ambient"].color();
  if (node.has("diffuse")) light.diffuse = node["diffuse"].color();
  if (node.has("specular")) light.specular = node["specular"].color();
  return light;
}

Material parse_material(const Node& node) {
  if (!node.json().is_object()) node.expected("an object");
  const std::string type = node["type"].name(kMaterialTypes);
  if (type == "mirror") {
    node.object({"type", "tint"});
    Mirror m;
    if (node.has("tint")) m.tint = node["tint"].color();
    return m;
  }
  if (type == "glass") {
    node.object({"type", "ior", "tint", "absorption"});
    Glass m;
    if (node.has("ior")) m.ior = node["ior"].positive();
    if (node.has("tint")) m.tint = node["tint"].color();
    if (node.has("absorption")) m.absorption = node["absorption"].color();
    return m;
  }
  if (type == "phong") {
    node.object(
        {"type", "color", "specular", "shininess", "texture", "mapping", "texenv", "blend_color", "texgen"});
    Phong m;
    if (node.has("color")) m.color = node["color"].color();
    if (node.has("specular")) m.specular = node["specular"].color();
    if (node.has("shininess"))
      m.shininess = float(node["shininess"].number(0.0, 128.0, false, "a number in [0, 128]"));
    if (node.has("texture")) {
      const Node texture = node["texture"];
      const ImageSource source = parse_image_source(texture, true);
      m.texture = texture.checked([&] { return make_texture(source); });
    }
    if (node.has("mapping")) m.mapping = parse_surface_mapping(node["mapping"].name(kMappings));
    if (node.has("texenv")) m.texenv = parse_tex_env(node["texenv"].name(kTexEnvs));
    if (node.has("blend_color")) m.blend_color = node["blend_color"].color();
    if (node.has("texgen")) m.texgen = parse_tex_gen(node["texgen"].name(kTexGens));
    return m;
  }
  node.object({"type", "color"});
  const Color color = node.has("color") ? node["color"].color() : Color(type == "diffuse" ? 0.8f : 1.0f);
  if (type == "diffuse") return Diffuse{color};
  return Emissive{color};
}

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

void parse_object(const Node& node, Scene& scene) {
  if (!node.json().is_object()) node.expected("an object");
  const std::string type = node["type"].name(kObjectTypes);
  Names keys{"type", "material", "role", "transform"};
  Names required{"material"};
  const auto add = [&](std::initializer_list<const char*> own,
                       std::initializer_list<const char*> own_required) {
    keys.insert(keys.end(), own.begin(), own.end());
    required.insert(required.end(), own_required.begin(), own_required.end());
  };
  if (type == "sphere") add({"center", "radius"}, {"radius"});
  if (type == "mesh") add({"vertices", "indices", "normals", "uvs"}, {"vertices", "indices"});
  if (type == "mesh_file") add({"path"}, {"path"});
  if (type == "torus") add({"major_radius", "minor_radius"}, {"major_radius", "minor_radius"});
  if (type == "box") add({"min", "max"}, {"min", "max"});
  if (type == "plane") add({"size", "divisions"}, {"size"});
  if (type == "teapot") add({"level"}, {});
  node.object(keys, required);

  Material material = parse_material(node["material"]);
  const Role role = node.has("role") ? parse_role(node["role"].name(kRoles)) : Role::Object;
  const Mat4 world_from_object = node.has("transform") ? parse_transform(node["transform"]) : Mat4(1.0f);
  ObjectSource source;
  if (type == "sphere") {
    source = SphereSource{node.has("center") ? node["center"].vec3() : Vec3(0.0f), node["radius"].positive()};
  } else if (type == "mesh") {
    source = MeshSource{parse_inline_mesh(node)};
  } else if (type == "mesh_file") {
    source = MeshFileSource{node["path"].existing_file()};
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

RenderOptions parse_options(const Node& node) {
  node.object({"mode", "filter", "spp", "threads", "max_depth", "aovs"});
  RenderOptions options;
  if (node.has("mode")) options.mode = parse_mode(node["mode"].name(mode_names()));
  if (node.has("filter")) options.filter = parse_filter(node["filter"].name(kFilters));
  if (node.has("spp")) options.spp = node["spp"].integer(1, 4096);
  if (node.has("threads")) options.threads = node["threads"].integer(0, 1024);
  if (node.has("max_depth")) options.max_depth = node["max_depth"].integer(1, kMaxRaytraceDepth);
  if (node.has("aovs")) {
    const Node aovs = node["aovs"];
    const std::size_t count = aovs.array(0, "an array of AOV names");
    for (std::size_t k = 0; k < count; ++k) options.aovs.add(parse_aov(aovs[k].name(aov_names())));
  }
  node.checked([&] {
    validate(options);
    return 0;
  });
  return options;
}

ProbeDeclaration parse_probe(const Node& node) {
  node.object({"at", "size", "parallax", "proxy", "exclude_objects", "max_depth", "filter", "spp"}, {"at"});
  ProbeDeclaration d;
  d.at = node["at"].vec3();
  if (node.has("size")) d.size = node["size"].integer(1, kMaxCaptureSize);
  if (node.has("parallax")) d.parallax = parse_parallax(node["parallax"].name(kParallaxNames));
  if (node.has("exclude_objects")) d.exclude_objects = node["exclude_objects"].boolean();
  if (node.has("max_depth")) d.max_depth = node["max_depth"].integer(1, kMaxRaytraceDepth);
  if (node.has("filter")) d.filter = parse_filter(node["filter"].name(kFilters));
  if (node.has("spp")) d.spp = node["spp"].integer(1, 4096);
  if (d.parallax == Parallax::None) {
    if (node.has("proxy")) node["proxy"].fail("unexpected field \"proxy\": parallax \"none\" has no proxy");
    return d;
  }
  const std::string kind = parallax_name(d.parallax);
  const Node proxy = node["proxy"];
  proxy.object({kind}, {kind});
  const Node shape = proxy[kind];
  if (d.parallax == Parallax::Box) {
    if (shape.array() != 2) shape.expected("[[x0, y0, z0], [x1, y1, z1]]");
    d.box = {shape[0].vec3(), shape[1].vec3()};
    if (!(d.box.min.x < d.box.max.x && d.box.min.y < d.box.max.y && d.box.min.z < d.box.max.z))
      shape[1].expected("a corner above the first on every axis");
  } else {
    shape.object({"center", "radius"}, {"center", "radius"});
    d.sphere = {shape["center"].vec3(), shape["radius"].positive()};
  }
  return d;
}

// A built-in as the layout asked for (cube faces width / 4 and sphere maps width / 2 keep
// about the lat-long map's texel angle).
std::shared_ptr<const EnvironmentMap> builtin_environment_map(const ImageSource& source) {
  auto latlong = std::make_shared<const LatLongMap>(builtin_environment(source.builtin, source.width));
  if (source.layout == "cube") return to_cube(*latlong, std::max(1, source.width / 4));
  if (source.layout == "sphere") return to_sphere(*latlong, std::max(1, source.width / 2));
  return latlong;
}

// A built-in as a texture image: lat-long as is, or its sphere map (for texgen sphere).
Image builtin_texture(const ImageSource& source) {
  Image latlong = builtin_environment(source.builtin, source.width);
  if (source.layout != "sphere") return latlong;
  return to_sphere(LatLongMap(std::move(latlong)), std::max(1, source.width / 2))->image();
}

// Writes a map that has no description beside the scene file: lat-long and cube maps as they
// are (latlong, cross); a sphere map, whose view a file cannot record, as a lat-long map.
ImageSource write_side_environment(const EnvironmentMap& map, const std::string& path) {
  ImageSource source;
  source.file = path;
  source.layout = map.layout() == Layout::Cube ? "cross" : "latlong";
  if (map.layout() == Layout::Sphere) {
    const int size = int(std::lround(4.0f / map.texel_angle()));  // texel_angle() = 4 / S
    save_environment(*to_latlong(map, 2 * std::max(1, size)), path, "latlong");
  } else {
    save_environment(map, path, source.layout);
  }
  return source;
}

// ---- writing ----

OutJson out(const Vec2& v) { return OutJson::array({v.x, v.y}); }
OutJson out(const Vec3& v) { return OutJson::array({v.x, v.y, v.z}); }

struct Writer {
  fs::path base_dir;
  std::string side_file_stem;

  std::string relative(const std::string& file) const {
    const fs::path absolute = fs::absolute(file).lexically_normal();
    const fs::path rel = absolute.lexically_relative(fs::absolute(base_dir).lexically_normal());
    return (rel.empty() ? absolute : rel).generic_string();
  }

  OutJson image_source(const ImageSource& s, bool texture) const {
    if (!s.builtin.empty()) return OutJson{{"builtin", s.builtin}, {"width", s.width}, {"layout", s.layout}};
    if (texture) return OutJson{{"file", relative(s.file)}};
    return OutJson{{"file", relative(s.file)}, {"layout", s.layout}, {"mirror", s.mirror}};
  }

  // An environment or texture not made from a description is written beside the scene file.
  std::string side_file(const std::string& suffix, const std::string& what) const {
    if (side_file_stem.empty()) {
      throw InvalidArgument(
          concat("cannot save the scene: ", what,
                 " was not loaded from a file or a built-in, and no side file was allowed"));
    }
    return concat(side_file_stem, ".", suffix, ".exr");
  }

  OutJson environment(const std::shared_ptr<const EnvironmentMap>& map) const {
    if (auto source = registry().find(map.get())) return image_source(*source, false);
    return image_source(write_side_environment(*map, side_file("environment", "the environment map")), false);
  }

  OutJson texture(const std::shared_ptr<const Image>& image, std::uint32_t id) const {
    if (auto source = registry().find(image.get())) return image_source(*source, true);
    ImageSource s;
    s.file = side_file(concat("texture", id), concat("the texture of object ", id));
    write_image(s.file, *image);
    return image_source(s, true);
  }

  OutJson material(const Material& material, std::uint32_t id) const {
    OutJson j{{"type", material_kind(material)}};
    if (auto* m = std::get_if<Mirror>(&material)) j["tint"] = out(m->tint);
    if (auto* m = std::get_if<Glass>(&material))
      j["ior"] = m->ior, j["tint"] = out(m->tint), j["absorption"] = out(m->absorption);
    if (auto* m = std::get_if<Diffuse>(&material)) j["color"] = out(m->color);
    if (auto* m = std::get_if<Emissive>(&material)) j["color"] = out(m->color);
    if (auto* m = std::get_if<Phong>(&material)) {
      j["color"] = out(m->color), j["specular"] = out(m->specular), j["shininess"] = m->shininess;
      if (m->texture) j["texture"] = texture(m->texture, id);
      j["mapping"] = surface_mapping_name(m->mapping), j["texenv"] = tex_env_name(m->texenv);
      j["blend_color"] = out(m->blend_color), j["texgen"] = tex_gen_name(m->texgen);
    }
    return j;
  }

  OutJson object(const SceneObject& object) const {
    OutJson j{{"type", source_kind(object.source)}};
    std::visit(
        [&](const auto& s) {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, SphereSource>) j["center"] = out(s.center), j["radius"] = s.radius;
          if constexpr (std::is_same_v<S, MeshFileSource>) j["path"] = relative(s.path);
          if constexpr (std::is_same_v<S, TorusSource>)
            j["major_radius"] = s.major_radius, j["minor_radius"] = s.minor_radius;
          if constexpr (std::is_same_v<S, BoxSource>) j["min"] = out(s.min), j["max"] = out(s.max);
          if constexpr (std::is_same_v<S, PlaneSource>) j["size"] = out(s.size), j["divisions"] = s.divisions;
          if constexpr (std::is_same_v<S, TeapotSource>) j["level"] = s.level;
          if constexpr (std::is_same_v<S, MeshSource>) {
            OutJson vertices = OutJson::array(), indices = OutJson::array();
            for (const Vec3& p : s.mesh.positions) vertices.push_back(out(p));
            for (const IVec3& t : s.mesh.triangles) indices.push_back({t.x, t.y, t.z});
            j["vertices"] = vertices, j["indices"] = indices;
            if (!s.mesh.normals.empty()) {
              j["normals"] = OutJson::array();
              for (const Vec3& n : s.mesh.normals) j["normals"].push_back(out(n));
            }
            if (!s.mesh.uvs.empty()) {
              j["uvs"] = OutJson::array();
              for (const Vec2& uv : s.mesh.uvs) j["uvs"].push_back(out(uv));
            }
          }
        },
        object.source);
    j["material"] = material(object.material, object.id);
    j["role"] = role_name(object.role);
    j["transform"] = OutJson::array();
    if (object.world_from_object != Mat4(1.0f)) {
      OutJson matrix = OutJson::array();
      for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) matrix.push_back(object.world_from_object[col][row]);
      }
      j["transform"].push_back({{"matrix", matrix}});
    }
    return j;
  }
};

OutJson probe_json(const ProbeDeclaration& d) {
  OutJson j{{"at", out(d.at)}, {"size", d.size}, {"parallax", parallax_name(d.parallax)}};
  if (d.parallax == Parallax::Box) j["proxy"] = {{"box", {out(d.box.min), out(d.box.max)}}};
  if (d.parallax == Parallax::Sphere)
    j["proxy"] = {{"sphere", {{"center", out(d.sphere.center)}, {"radius", d.sphere.radius}}}};
  j["exclude_objects"] = d.exclude_objects, j["max_depth"] = d.max_depth;
  j["filter"] = filter_name(d.filter), j["spp"] = d.spp;
  return j;
}

OutJson light_json(const Light& light) {
  return {{"position", out(light.position)},
          {"ambient", out(light.ambient)},
          {"diffuse", out(light.diffuse)},
          {"specular", out(light.specular)}};
}

// The canonical JSON of what a probe capture sees besides pixels and meshes (probe_cache.h):
// the light and the objects it can hit, with paths absolute.
std::string capture_scene_text(const Scene& scene, bool exclude_objects) {
  const Writer writer{fs::path("/"), ""};
  OutJson objects = OutJson::array();
  for (const SceneObject& object : scene.objects()) {
    if (!exclude_objects || object.role != Role::Object) objects.push_back(writer.object(object));
  }
  return OutJson{{"light", light_json(scene.light())}, {"objects", objects}}.dump();
}

// For callers other than the parser (which checks each field with its pointer).
void check_source(const ImageSource& source, bool texture) {
  const bool builtin = !source.builtin.empty();
  const Names& layouts =
      builtin ? (texture ? kTextureLayouts : kBuiltinLayouts) : (texture ? kTextureLayouts : kFileLayouts);
  if (builtin == !source.file.empty())
    throw InvalidArgument("an image source names exactly one of builtin and file");
  if (builtin && std::find(kBuiltins.begin(), kBuiltins.end(), source.builtin) == kBuiltins.end()) {
    throw InvalidArgument(concat("unknown built-in environment \"", source.builtin, "\"; expected one of ",
                                 quoted_list(kBuiltins)));
  }
  if (std::find(layouts.begin(), layouts.end(), source.layout) == layouts.end()) {
    throw InvalidArgument(concat("layout \"", source.layout, "\"; expected one of ", quoted_list(layouts)));
  }
}

}  // namespace

std::shared_ptr<const EnvironmentMap> make_environment(const ImageSource& source) {
  check_source(source, false);
  std::shared_ptr<const EnvironmentMap> map;
  if (!source.builtin.empty()) {
    map = builtin_environment_map(source);
  } else {
    map = load_environment(source.file, source.layout, source.mirror);
  }
  registry().remember(map, source);
  return map;
}

std::shared_ptr<const Image> make_texture(const ImageSource& source) {
  check_source(source, true);
  std::shared_ptr<const Image> image;
  if (!source.builtin.empty()) {
    image = std::make_shared<const Image>(builtin_texture(source));
  } else {
    image = std::make_shared<const Image>(read_image(source.file));
  }
  registry().remember(image, source);
  return image;
}

SceneFile parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C: ..."
    const std::string what = e.what();
    const std::size_t at = what.find("parse error");
    throw IoError(concat(name, ": not valid JSON: ", at == std::string::npos ? what : what.substr(at)));
  }
  const Context context{name, fs::path(base_dir)};
  const Node top(root, "", context);
  top.object(kTopKeys, {"camera", "environment", "objects"});
  if (top.has("$schema")) top["$schema"].string();

  const Camera camera = parse_camera(top["camera"]);
  const Node environment = top["environment"];
  const ImageSource env_source = parse_image_source(environment, false);
  SceneFile file{Scene(environment.checked([&] { return make_environment(env_source); })), camera,
                 RenderOptions{}, std::nullopt};
  if (top.has("light")) {
    const Light light = parse_light(top["light"]);
    top["light"].checked([&] {
      file.scene.set_light(light);
      return 0;
    });
  }
  const Node objects = top["objects"];
  const std::size_t count = objects.array(0, "an array of objects");
  for (std::size_t k = 0; k < count; ++k) parse_object(objects[k], file.scene);
  if (top.has("render")) file.options = parse_options(top["render"]);
  if (top.has("probe")) {
    const Node node = top["probe"];
    const ProbeDeclaration declaration = parse_probe(node);
    file.probe = node.checked([&] {
      return load_declared_probe(file.scene, declaration,
                                 capture_scene_text(file.scene, declaration.exclude_objects),
                                 file.options.threads);
    });
    if (file.options.mode == Mode::EnvMap) file.options.probe = file.probe->probe;
  }
  return file;
}

ProbeDeclaration parse_probe_declaration(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InvalidArgument(concat(name, ": not valid JSON: ", e.what()));
  }
  const Context context{name, fs::path(".")};
  return parse_probe(Node(root, "/probe", context));
}

std::string probe_declaration_json(const ProbeDeclaration& declaration) { return probe_json(declaration).dump(); }

SceneFile load_scene(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw FileNotFound(concat(path, ": scene file not found"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw IoError(concat(path, ": cannot read the scene file"));
  return parse_scene(text.str(), path, fs::absolute(path).parent_path().string());
}

std::string scene_to_json(const Scene& scene, const Camera& camera, const RenderOptions& options,
                          const std::string& base_dir, const std::string& side_file_stem,
                          const std::optional<ProbeDeclaration>& probe) {
  validate(options);
  const Writer writer{fs::path(base_dir), side_file_stem};
  const Light& light = scene.light();
  OutJson objects = OutJson::array();
  for (const SceneObject& object : scene.objects()) objects.push_back(writer.object(object));
  OutJson aovs = OutJson::array();
  for (int k = 0; k < kAovCount; ++k) {
    if (options.aovs.contains(Aov(k))) aovs.push_back(aov_name(Aov(k)));
  }
  OutJson root{
      {"camera",
       {{"eye", out(camera.eye())},
        {"target", out(camera.target())},
        {"up", out(camera.up())},
        {"fov_y", camera.fov_y_degrees()},
        {"width", camera.width()},
        {"height", camera.height()}}},
      {"environment", writer.environment(scene.environment())},
      {"light", light_json(light)},
      {"objects", objects},
      {"render",
       {{"mode", mode_name(options.mode)},
        {"filter", filter_name(options.filter)},
        {"spp", options.spp},
        {"threads", options.threads},
        {"max_depth", options.max_depth},
        {"aovs", aovs}}},
  };
  if (probe) root["probe"] = probe_json(*probe);
  return root.dump(2) + "\n";
}

void save_scene(const std::string& path, const Scene& scene, const Camera& camera,
                const RenderOptions& options, const std::optional<ProbeDeclaration>& probe) {
  const fs::path target = fs::absolute(path);
  std::error_code error;
  if (!fs::is_directory(target.parent_path(), error)) {
    throw IoError(concat(path, ": cannot write the scene file: folder ", target.parent_path().string(),
                         " does not exist"));
  }
  const fs::path stem = target.parent_path() / target.stem();
  const std::string text =
      scene_to_json(scene, camera, options, target.parent_path().string(), stem.string(), probe);
  const fs::path temporary = fs::path(target.string() + ".tmp");
  {
    std::ofstream outfile(temporary, std::ios::binary | std::ios::trunc);
    outfile << text;
    outfile.close();
    if (!outfile) {
      fs::remove(temporary, error);
      throw IoError(concat(path, ": cannot write the scene file"));
    }
  }
  fs::rename(temporary, target, error);
  if (error) {
    fs::remove(temporary, error);
    throw IoError(concat(path, ": cannot write the scene file: ", error.message()));
  }
}

}  // namespace envmap
