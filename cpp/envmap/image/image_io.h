#pragma once
/// Image files, through OpenImageIO (the only user of it). EXR, HDR, PNG, JPEG, TIFF, BMP.
/// In memory every image is float32 linear: 8- and 16-bit files are sRGB-decoded on read and
/// sRGB-encoded (with rounding, clamped to [0, 1]) on write; EXR, HDR and float TIFF stay
/// linear. Writes go to a temporary file in the destination folder that is renamed over the
/// destination only when complete, so a failure never leaves a partial file.

#include <string>
#include <vector>

#include "envmap/image/image.h"

namespace envmap {

/// Reads an image file. Throws FileNotFound if it does not exist, IoError (naming the file and
/// OpenImageIO's reason) if it cannot be decoded.
Image read_image(const std::string& path);

/// Writes `image` to `path`, the format chosen by the extension. `channel_names` (optional, one
/// per channel) names EXR channels, e.g. {"R","G","B","depth.Z"}; formats that cannot hold the
/// channel count (PNG/JPEG/BMP beyond 4, HDR beyond 3) throw InvalidArgument.
/// Throws IoError naming the path if the folder is missing or unwritable.
void write_image(const std::string& path, const Image& image,
                 const std::vector<std::string>& channel_names = {});

/// True if the extension of `path` names a format that stores linear floats (EXR, HDR, float TIFF is not inferred).
bool is_linear_format(const std::string& path);

}  // namespace envmap
