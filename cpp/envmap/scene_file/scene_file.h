#pragma once
/// JSON scene files <-> (Scene, Camera, RenderOptions), shared by every front end (Python,
/// `envmap render`, `envmap-render`). The format is described in docs/scene-format.md and,
/// exactly, by the JSON Schema docs/scene.schema.json. nlohmann-json stays inside the .cpp.
///
/// Reading is strict. Every problem throws with a message
///   "<file>: <JSON pointer>: <what was expected>, got <value>"
/// e.g. `scene.json: /objects/2/material/ior: expected a number > 0, got "glass"`:
/// InvalidArgument for an unknown field (with the nearest valid name: "did you mean 'radius'?"),
/// a wrong type, a value out of range or a missing required field; FileNotFound for a missing
/// scene, environment, texture or mesh file; IoError for a file that is not valid JSON.
/// Relative paths in a scene file are relative to the folder holding it.
///
/// Writing is canonical: every field is written, with its value (defaults included), object
/// transforms as one row-major {"matrix": [16 numbers]}, paths relative to the written file's
/// folder. So save(load(f)) loads back to the same scene and saves to identical JSON.
///
/// What the writer writes back by reference, the objects keep themselves (no registry): an
/// environment map or texture made by make_environment / make_texture (so by the reader) keeps
/// its ImageSource (EnvironmentMap::source(), Image::source()); a probe the reader captured keeps
/// its declaration (Probe::declaration()).
///
/// The implementation, one file per part (nlohmann-json only in scene_file/'s .cpp files and
/// its internal headers json_node.h, parts.h, sources.h):
///   json_node.h/.cpp      JSON pointers, typed getters, "unknown field ... did you mean" errors
///   sources.h/.cpp        environments and textures from files and built-ins, and back
///   settings.cpp          camera, light, render options     (parse and write side by side)
///   materials.cpp         materials
///   objects.cpp           objects and transforms
///   probe_declaration.cpp "probe"
///   reader.cpp            load_scene, parse_scene
///   writer.cpp            scene_to_json, save_scene

#include <memory>
#include <optional>
#include <string>

#include "envmap/environment/environment_map.h"
#include "envmap/image/image.h"
#include "envmap/image/image_source.h"
#include "envmap/scene/camera.h"
#include "envmap/render/options.h"
#include "envmap/probe/probe_cache.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// Makes the environment map `source` (image/image_source.h) describes; throws InvalidArgument /
/// FileNotFound / IoError. The map keeps `source` (EnvironmentMap::source()), so save_scene()
/// writes it back by reference.
std::shared_ptr<const EnvironmentMap> make_environment(const ImageSource& source);
/// Makes a Phong texture image (linear, as read by image_io.h); it keeps `source` (Image::source())
/// like make_environment.
std::shared_ptr<const Image> make_texture(const ImageSource& source);

/// What a scene file holds.
struct SceneFile {
  Scene scene;
  Camera camera;
  /// options.probe is the declared probe's when the file's mode is envmap (validate() refuses a
  /// probe in the other modes); a front end overriding the mode takes it from `probe`.
  RenderOptions options;
  /// The file's "probe", captured (or read from the cache, probe_cache.h) while loading.
  std::optional<DeclaredProbe> probe;
};

/// Reads and validates a scene file (see the top of this file for the errors).
SceneFile load_scene(const std::string& path);
/// Parses scene-file text; `name` labels error messages, `base_dir` resolves relative paths.
SceneFile parse_scene(const std::string& text, const std::string& name, const std::string& base_dir);

/// A "probe" declaration as JSON text (the value of the key), checked as parse_scene checks it
/// (errors labelled "<name>: /probe/..."), and back (canonical, one line).
ProbeDeclaration parse_probe_declaration(const std::string& text, const std::string& name = "<probe>");
std::string probe_declaration_json(const ProbeDeclaration& declaration);

/// The canonical JSON text of a scene (2-space indent, trailing newline). Relative paths are
/// written relative to `base_dir`. An environment map or texture without a source (one not made
/// by make_environment / make_texture, e.g. built from a numpy array) cannot be written by
/// reference: throws
/// InvalidArgument naming it, unless `side_file_stem` is given: then it is written beside, as
/// "<side_file_stem>.environment.exr" / "<side_file_stem>.texture<id>.exr" (lat-long / as is).
/// `probe`, if given, is written as the file's "probe" declaration (not its pixels); a probe the
/// reader captured has it as Probe::declaration().
std::string scene_to_json(const Scene& scene, const Camera& camera, const RenderOptions& options,
                          const std::string& base_dir, const std::string& side_file_stem = "",
                          const std::optional<ProbeDeclaration>& probe = std::nullopt);

/// Writes scene_to_json(...) to `path` (atomically: a temporary file renamed over it), with side
/// files named after `path` without its extension. Throws IoError if the folder is unwritable.
void save_scene(const std::string& path, const Scene& scene, const Camera& camera,
                const RenderOptions& options, const std::optional<ProbeDeclaration>& probe = std::nullopt);

}  // namespace envmap
