#pragma once
/// Writing a render to files, the same way from every front end (envmap render, envmap-render):
/// the colour image at `path` (any image_io format: EXR/HDR linear, PNG/JPEG sRGB-encoded), and,
/// when AOVs were rendered, all of them in one multi-channel EXR beside it,
/// "<path without extension>.aovs.exr", in Aov order, channels named "<aov>" for one channel
/// (depth, object_id), "<aov>.U", "<aov>.V" for uv and "<aov>.X", ".Y", ".Z" for three.
/// Depth's +infinity on a miss is stored as is (EXR holds it).

#include <string>
#include <vector>

#include "envmap/render/render.h"

namespace envmap {

/// The path of the AOV file for an image written at `path`.
std::string aov_path(const std::string& path);

/// Writes the image and (if any) the AOV file; returns the paths written, image first.
/// Throws as write_image (IoError naming the path, InvalidArgument for a format that cannot
/// hold the image). Each file is written atomically.
std::vector<std::string> write_render(const std::string& path, const RenderResult& result);

}  // namespace envmap
