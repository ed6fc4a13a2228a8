#pragma once
/// Internal to scene_file/: the parse and write functions of each part of a scene file, declared
/// side by side as they are defined, one file per group:
///   settings.cpp           camera, light, render options
///   materials.cpp          materials (a Phong texture through sources.h)
///   objects.cpp            objects: shapes, meshes, transforms
///   probe_declaration.cpp  "probe"
///   sources.h / .cpp       environments and textures: files and built-ins
/// Each parse_* checks its JSON with Node (json_node.h); each *_json writes the canonical form:
/// every field, defaults included.

#include <cstdint>
#include <filesystem>
#include <string>

#include "envmap/material/material.h"
#include "envmap/probe/probe_cache.h"
#include "envmap/render/options.h"
#include "envmap/scene/camera.h"
#include "envmap/scene/scene.h"
#include "envmap/scene_file/json_node.h"

namespace envmap::scene_file {

/// Where a scene is being written: paths are written relative to `base_dir`; an environment
/// map or texture with no source is written as a side file "<side_file_stem>.<suffix>.exr",
/// or refused if `side_file_stem` is empty.
struct WriteContext {
  std::filesystem::path base_dir;
  std::string side_file_stem;

  /// `file` relative to base_dir (absolute if it has no relative form, e.g. another drive).
  std::string relative(const std::string& file) const;
  /// The side file for `suffix` ("environment", "texture3"); throws InvalidArgument naming
  /// `what` if side files are not allowed.
  std::string side_file(const std::string& suffix, const std::string& what) const;
};

// ---- settings.cpp ----
Camera parse_camera(const Node& node);
OutJson camera_json(const Camera& camera);
Light parse_light(const Node& node);
OutJson light_json(const Light& light);
/// Validated (validate(options)), errors labelled with the node.
RenderOptions parse_options(const Node& node);
OutJson options_json(const RenderOptions& options);

// ---- materials.cpp ----
Material parse_material(const Node& node);
/// `id`: the object's, naming its texture's side file.
OutJson material_json(const Material& material, std::uint32_t id, const WriteContext& context);

// ---- objects.cpp ----
/// A "transform" list (object "transform", environment "to_world"): steps compose like calls on
/// the OpenGL matrix stack, the first outermost; written back as one matrix step (none for the
/// identity).
Mat4 parse_transform(const Node& node);
OutJson transform_json(const Mat4& world_from_object);
/// Adds the object `node` describes to `scene`.
void parse_object(const Node& node, Scene& scene);
OutJson object_json(const SceneObject& object, const WriteContext& context);

// ---- probe_declaration.cpp ----
ProbeDeclaration parse_probe(const Node& node);
OutJson probe_json(const ProbeDeclaration& declaration);
/// The canonical JSON of what a probe capture sees besides pixels and meshes (probe_cache.h):
/// the light and the objects it can hit, with paths absolute.
std::string capture_scene_text(const Scene& scene, bool exclude_objects);

}  // namespace envmap::scene_file
