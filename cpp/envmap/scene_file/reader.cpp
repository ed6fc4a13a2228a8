// Reading a scene file (scene_file.h): the top level; each part is parsed by its group's file
// (parts.h).
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "envmap/core/error.h"
#include "envmap/scene_file/parts.h"
#include "envmap/scene_file/scene_file.h"
#include "envmap/scene_file/sources.h"

namespace envmap {
namespace fs = std::filesystem;

namespace {
const scene_file::Names kTopKeys{"$schema", "camera", "environment", "light", "objects", "probe", "render"};
}  // namespace

SceneFile parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
  using scene_file::Node;
  const scene_file::Json root = scene_file::parse_json(text, name);
  const scene_file::Context context{name, fs::path(base_dir)};
  const Node top(root, "", context);
  top.object(kTopKeys, {"camera", "environment", "objects"});
  if (top.has("$schema")) top["$schema"].string();

  const Camera camera = scene_file::parse_camera(top["camera"]);
  const Node environment = top["environment"];
  SceneFile file{Scene(scene_file::parse_environment(environment)), camera, RenderOptions{}, std::nullopt};
  if (top.has("light")) {
    const Light light = scene_file::parse_light(top["light"]);
    top["light"].checked([&] {
      file.scene.set_light(light);
      return 0;
    });
  }
  const Node objects = top["objects"];
  const std::size_t count = objects.array(0, "an array of objects");
  for (std::size_t k = 0; k < count; ++k) scene_file::parse_object(objects[k], file.scene);
  if (top.has("render")) file.options = scene_file::parse_options(top["render"]);
  if (top.has("probe")) {
    const Node node = top["probe"];
    const ProbeDeclaration declaration = scene_file::parse_probe(node);
    file.probe = node.checked([&] {
      return load_declared_probe(file.scene, declaration,
                                 scene_file::capture_scene_text(file.scene, declaration.exclude_objects),
                                 file.options.threads);
    });
    if (file.options.mode == Mode::EnvMap) file.options.probe = file.probe->probe;
  }
  return file;
}

SceneFile load_scene(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw FileNotFound(concat(path, ": scene file not found"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw IoError(concat(path, ": cannot read the scene file"));
  return parse_scene(text.str(), path, fs::absolute(path).parent_path().string());
}

}  // namespace envmap
