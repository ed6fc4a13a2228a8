#pragma once
/// Internal to scene_file/: environment maps and texture images made from a scene file's
/// {"builtin": ...} or {"file": ...} (an ImageSource, image/image_source.h), and written back.
/// A map or image made here keeps its source (EnvironmentMap::source(), Image::source()), so the
/// writer writes it by reference; one without a source is written as a side file beside the scene.
/// make_environment() and make_texture() themselves are public, in scene_file.h.

#include <cstdint>
#include <memory>

#include "envmap/environment/environment_map.h"
#include "envmap/image/image.h"
#include "envmap/image/image_source.h"
#include "envmap/scene_file/json_node.h"
#include "envmap/scene_file/parts.h"

namespace envmap::scene_file {

/// An environment ("texture" false) or a Phong texture source, checked field by field.
ImageSource parse_image_source(const Node& node, bool texture);
/// The canonical JSON of a source (paths relative to context.base_dir).
OutJson image_source_json(const ImageSource& source, bool texture, const WriteContext& context);

/// The scene's "environment": its source made into a map (make_environment), with its optional
/// "to_world" (a transform list of rotations only) and "scale" (a number >= 0) applied.
std::shared_ptr<const EnvironmentMap> parse_environment(const Node& node);
/// The scene's environment: its source, or a side file written now (see WriteContext), and its
/// "to_world" and "scale" when they are not the identity and 1.
OutJson environment_json(const EnvironmentMap& map, const WriteContext& context);
/// Object `id`'s Phong texture: its source, or a side file written now.
OutJson texture_json(const Image& image, std::uint32_t id, const WriteContext& context);

}  // namespace envmap::scene_file
