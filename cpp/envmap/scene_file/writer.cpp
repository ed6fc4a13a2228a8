// Writing a scene file (scene_file.h): the top level and the atomic file write; each part is
// written by its group's file (parts.h).
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

#include "envmap/core/error.h"
#include "envmap/scene_file/parts.h"
#include "envmap/scene_file/scene_file.h"
#include "envmap/scene_file/sources.h"

namespace envmap {
namespace fs = std::filesystem;

namespace scene_file {

std::string WriteContext::relative(const std::string& file) const {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  const fs::path rel = absolute.lexically_relative(fs::absolute(base_dir).lexically_normal());
  return (rel.empty() ? absolute : rel).generic_string();
}

std::string WriteContext::side_file(const std::string& suffix, const std::string& what) const {
  if (side_file_stem.empty()) {
    throw InvalidArgument(concat("cannot save the scene: ", what,
                                 " was not loaded from a file or a built-in, and no side file was allowed"));
  }
  return concat(side_file_stem, ".", suffix, ".exr");
}

}  // namespace scene_file

std::string scene_to_json(const Scene& scene, const Camera& camera, const RenderOptions& options,
                          const std::string& base_dir, const std::string& side_file_stem,
                          const std::optional<ProbeDeclaration>& probe) {
  using scene_file::OutJson;
  validate(options);
  const scene_file::WriteContext context{fs::path(base_dir), side_file_stem};
  OutJson objects = OutJson::array();
  for (const SceneObject& object : scene.objects()) {
    objects.push_back(scene_file::object_json(object, context));
  }
  OutJson root{
      {"camera", scene_file::camera_json(camera)},
      {"environment", scene_file::environment_json(*scene.environment(), context)},
      {"light", scene_file::light_json(scene.light())},
      {"objects", objects},
      {"render", scene_file::options_json(options)},
  };
  if (probe) root["probe"] = scene_file::probe_json(*probe);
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
