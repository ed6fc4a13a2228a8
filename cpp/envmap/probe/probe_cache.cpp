#include "envmap/probe/probe_cache.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/map_io.h"
#include "envmap/environment/flat_map.h"
#include "envmap/image/image_io.h"
#include "envmap/probe/capture.h"

namespace envmap {
namespace fs = std::filesystem;

namespace {

// FNV-1a 64: not cryptographic, but a cache key only has to tell honest inputs apart. Every
// variable-length field is preceded by its length, so concatenations cannot collide.
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t count) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < count; ++k) m_state = (m_state ^ p[k]) * 0x100000001b3ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  template <typename T>
  void array(const T* data, std::size_t count) {
    value(std::uint64_t(count));
    bytes(data, count * sizeof(T));
  }
  void text(const std::string& s) { array(s.data(), s.size()); }
  void image(const Image& image) {
    value(image.width()), value(image.height()), value(image.channels());
    array(image.data(), image.size());
  }
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(m_state));
    return out;
  }

 private:
  std::uint64_t m_state = 0xcbf29ce484222325ull;
};

void hash_environment(Fnv1a& h, const EnvironmentMap& map) {
  h.value(int(map.layout()));
  if (auto* cube = dynamic_cast<const CubeMap*>(&map)) {
    h.value(cube->size()), h.value(cube->channels());
    h.array(cube->data(),
            6 * std::size_t(cube->size()) * std::size_t(cube->size()) * std::size_t(cube->channels()));
  } else if (auto* latlong = dynamic_cast<const LatLongMap*>(&map)) {
    h.image(latlong->image());
  } else if (auto* sphere = dynamic_cast<const SphereMap*>(&map)) {
    h.image(sphere->image());
    h.value(sphere->eye_from_world());
  } else if (auto* flat = dynamic_cast<const FlatMap*>(&map)) {
    h.image(flat->image());
    h.value(flat->projection().fov);
  } else {
    // A map kind this hash does not know could change without the hash noticing.
    throw InvalidArgument("probe cache: cannot hash an environment map that is not lat-long, cube or a flat projection");
  }
  // Only when set, so the keys of untransformed maps stay as they were.
  if (map.rotated()) h.value(map.to_world());
  if (map.scaled()) h.value(map.scale());
}

std::string env(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

// The cached capture, or null if it is missing, unreadable or of the wrong shape.
std::shared_ptr<const CubeMap> read_cached(const std::string& file, int size) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return nullptr;
  try {
    const Image strip = read_image(file);
    if (strip.width() != 6 * size || strip.height() != size || strip.channels() != 3) return nullptr;
    return cube_from_image(strip, FileLayout::Strip, false, file);
  } catch (const Error&) {
    return nullptr;  // corrupt: captured again and overwritten
  }
}

}  // namespace

std::string probe_cache_dir() {
  if (const std::string dir = env("ENVMAP_CACHE_DIR"); !dir.empty()) return dir;
  if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty())
    return (fs::path(xdg) / "envmap" / "probes").string();
  if (const std::string home = env("HOME"); !home.empty())
    return (fs::path(home) / ".cache" / "envmap" / "probes").string();
  return "";
}

std::string probe_content_hash(const Scene& scene, const ProbeDeclaration& d, const std::string& scene_text) {
  Fnv1a h;
  h.text(concat("envmap probe cache ", kProbeCacheVersion, " ", ENVMAP_VERSION));
  h.value(d.at), h.value(d.size), h.value(d.exclude_objects), h.value(d.max_depth), h.value(int(d.filter));
  h.value(d.spp);
  h.text(scene_text);
  hash_environment(h, *scene.environment());
  for (const SceneObject& object : scene.objects()) {
    if (d.exclude_objects && object.role == Role::Object) continue;
    // The world-space geometry the tracer intersects, so a changed mesh file (whose scene text
    // is only its path) or tessellation changes the hash too.
    h.value(object.id), h.value(object.is_sphere), h.value(object.center), h.value(object.radius);
    h.array(object.mesh.positions.data(), object.mesh.positions.size());
    h.array(object.mesh.triangles.data(), object.mesh.triangles.size());
    h.array(object.mesh.normals.data(), object.mesh.normals.size());
    h.array(object.mesh.uvs.data(), object.mesh.uvs.size());
    const auto* phong = std::get_if<Phong>(&object.material);
    h.value(phong && phong->texture);
    if (phong && phong->texture) h.image(*phong->texture);
  }
  return h.hex();
}

DeclaredProbe load_declared_probe(const Scene& scene, const ProbeDeclaration& declaration,
                                  const std::string& scene_text, int threads) {
  DeclaredProbe out;
  out.declaration = declaration;
  out.hash = probe_content_hash(scene, declaration, scene_text);
  const std::string dir = probe_cache_dir();
  if (!dir.empty()) out.cache_file = (fs::path(dir) / (out.hash + ".exr")).string();

  std::shared_ptr<const CubeMap> map =
      out.cache_file.empty() ? nullptr : read_cached(out.cache_file, declaration.size);
  out.from_cache = map != nullptr;
  if (!map) {
    RenderOptions options;
    options.max_depth = declaration.max_depth;
    options.filter = declaration.filter;
    options.spp = declaration.spp;
    options.threads = threads;
    const std::shared_ptr<const CubeMap> captured =
        capture(scene, declaration.at, declaration.size, declaration.exclude_objects, options);
    map = captured;
    if (!out.cache_file.empty()) {
      try {  // best effort: an unwritable cache only costs the next load a capture
        std::error_code error;
        fs::create_directories(dir, error);
        write_image(out.cache_file, cube_to_image(*captured, FileLayout::Strip));
      } catch (const Error&) {
      }
    }
  }
  std::shared_ptr<Probe> probe;
  switch (declaration.parallax) {
    case Parallax::None:
      probe = std::make_shared<Probe>(map, declaration.at);
      break;
    case Parallax::Box:
      probe = std::make_shared<Probe>(map, declaration.at, declaration.box);
      break;
    case Parallax::Sphere:
      probe = std::make_shared<Probe>(map, declaration.at, declaration.sphere);
      break;
  }
  probe->set_declaration(declaration);
  out.probe = std::move(probe);
  return out;
}

}  // namespace envmap
