#pragma once
/// Writing a render to files, the same way from every front end (envmap render, envmap-render):
/// the colour image at `path` (any image_io format: EXR/HDR linear, PNG/JPEG sRGB-encoded), and,
/// when AOVs were rendered, all of them in one multi-channel EXR beside it,
/// "<path without extension>.aovs.exr", channels named "<aov>" for one channel (depth,
/// object_id, label, flags), "<aov>.U", "<aov>.V" for uv and "<aov>.X", ".Y", ".Z" for three.
/// EXR sorts channels by name, so the order the AOVs were asked in (or Aov order) is kept in the
/// header's string attribute "envmap:aovs", the AOV names comma-separated (envmap.read_aovs
/// reads it). Depth's +infinity on a miss is stored as is (EXR holds it). label, flags and
/// object_id are stored as 32-bit integer channels (ChannelType::Int32: EXR UINT holding the
/// bits of an int32, so object_id's -1 for a miss is 0xFFFFFFFF); the others as float32.
/// The image is written with `tonemap` (image_io.h: it applies to 8-bit formats only).

#include <string>
#include <vector>

#include "envmap/image/tonemap.h"
#include "envmap/render/options.h"
#include "envmap/render/render.h"

namespace envmap {

/// The path of the AOV file for an image written at `path`.
std::string aov_path(const std::string& path);

/// The name of the header attribute listing the AOVs in order.
inline constexpr const char* kAovOrderAttribute = "envmap:aovs";

/// Whether an AOV is stored as integers (label, flags, object_id).
bool is_integer_aov(Aov aov);

/// Writes the image and (if any) the AOV file (that one first, so a bad AOV leaves no image);
/// returns the paths written, image first.
/// `order` lists AOVs in the order they were asked for (AOVs of `result` missing from it follow
/// in Aov order; repeats are ignored). Throws as write_image (IoError naming the path,
/// InvalidArgument for a format that cannot hold the image). Each file is written atomically.
std::vector<std::string> write_render(const std::string& path, const RenderResult& result,
                                      const std::vector<Aov>& order = {}, const ToneMap& tonemap = {});

}  // namespace envmap
