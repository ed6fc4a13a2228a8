#pragma once
/// Image files, through OpenImageIO (the only user of it). EXR, HDR, PNG, JPEG, TIFF, BMP,
/// chosen by the (case-insensitive) extension: .exr .hdr .png .jpg .jpeg .tif .tiff .bmp.
/// In memory every image is float32 linear: 8- and 16-bit files are sRGB-decoded on read and
/// sRGB-encoded (with rounding, clamped to [0, 1]) on write; EXR, HDR and float TIFF stay
/// linear. Writes go to a temporary file in the destination folder that is renamed over the
/// destination only when complete, so a failure never leaves a partial file.
///
/// Reading. The first subimage at full resolution (its data window), every channel, in the
/// order OpenImageIO reports them (EXR stores channels sorted by name and OpenImageIO
/// reorders them, R, G, B first: use read_image_with_names to find an AOV by name).
/// Float files (EXR, HDR, float TIFF) are returned as stored. Integer files follow the colour
/// space OpenImageIO reports (oiio:ColorSpace): a linear one ("Linear", "lin_rec709", ...) is
/// only normalised to [0, 1]; "GammaX" / "gXY_rec709" (a PNG gAMA chunk) is decoded as
/// v^gamma; "sRGB", no tag or any other tag is decoded with the exact sRGB curve
/// (image/srgb.h). An alpha channel is never decoded, only normalised, and never
/// (un)premultiplied: values are kept as the file stores them (PNG: straight alpha; EXR:
/// premultiplied by convention).
///
/// Writing. PNG, JPEG, BMP: 8-bit, code = round(255 * srgb_encode(clamp(v, 0, 1))) (NaN -> 0),
/// alpha linearly; tagged sRGB. PNG takes 1 (grey), 2 (grey, alpha), 3 or 4 channels; BMP 1, 3
/// or 4; JPEG 1 or 3 (quality: OpenImageIO's default). EXR: float32 (not half, so values read
/// back bit-exact), zip-compressed, any channel count, named by `channel_names` or by default
/// Y | Y,A | R,G,B | R,G,B,A(,channel4, ...). TIFF: float32, linear, any channel count. HDR
/// (RGBE: 8-bit mantissas sharing an exponent, relative precision about 1/256, no negatives):
/// 3 channels, or 1 written as grey RGB.
/// Tone mapping (image/tonemap.h): 8-bit files are written from tone_mapped(image, tonemap);
/// linear files (EXR, HDR, TIFF) ignore `tonemap` and hold the values as given.

#include <string>
#include <vector>

#include "envmap/image/image.h"
#include "envmap/image/tonemap.h"

namespace envmap {

/// Reads an image file, by its content: any file OpenImageIO opens, whatever its extension
/// (maketx's .tx among them; writing alone chooses by extension). Throws FileNotFound if the
/// file does not exist, IoError (naming the file and OpenImageIO's reason) if it cannot be
/// decoded (empty, truncated, corrupt, or more than 2^31 values).
Image read_image(const std::string& path);

/// An image with the names of its channels as the file gives them.
struct NamedImage {
  Image image;
  std::vector<std::string> channel_names;
};

/// read_image(), also returning the channel names (e.g. EXR AOV layers "depth.Z").
NamedImage read_image_with_names(const std::string& path);

/// Writes `image` to `path`, the format chosen by the extension. `channel_names` (optional, one
/// per channel, distinct) names EXR channels, e.g. {"R","G","B","depth.Z"}; other formats take
/// none. A channel count the format cannot hold (see above), or names for a non-EXR file, throw
/// InvalidArgument before anything is written. Throws IoError naming the path if the folder is
/// missing or unwritable or the write fails; the destination is then untouched and no
/// temporary file remains.
void write_image(const std::string& path, const Image& image,
                 const std::vector<std::string>& channel_names = {}, const ToneMap& tonemap = {});

/// True if write_image stores linear floats for the extension of `path` (EXR, HDR, TIFF), false
/// for the 8-bit sRGB formats (PNG, JPEG, BMP). A TIFF read may still be 8-bit: this is about
/// what envmap writes. Throws InvalidArgument for an unsupported extension.
bool is_linear_format(const std::string& path);

}  // namespace envmap
