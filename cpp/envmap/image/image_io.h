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
/// Float files (EXR, HDR, float TIFF) are returned as stored. 32-bit integer EXR channels (EXR
/// UINT, as envmap writes its label, object_id and flags AOVs: see ChannelType) are returned as
/// the signed 32-bit integer their bits hold, converted to float (so 0xFFFFFFFF reads as -1). Integer files follow the colour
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
/// EXR channels may be stored as 32-bit integers instead (`channel_types`, ChannelType::Int32),
/// and an EXR may carry string attributes (`attributes`, e.g. "envmap:aovs").
/// Tone mapping (image/tonemap.h): 8-bit files are written from tone_mapped(image, tonemap);
/// linear files (EXR, HDR, TIFF) ignore `tonemap` and hold the values as given.

#include <string>
#include <utility>
#include <vector>

#include "envmap/image/image.h"
#include "envmap/image/tonemap.h"

namespace envmap {

/// Reads an image file, by its content: any file OpenImageIO opens, whatever its extension
/// (maketx's .tx among them; writing alone chooses by extension). Throws FileNotFound if the
/// file does not exist, IoError (naming the file and OpenImageIO's reason) if it cannot be
/// decoded (empty, truncated, corrupt, or more than 2^31 values).
Image read_image(const std::string& path);

/// A string attribute of an EXR header: (name, value).
using ImageAttribute = std::pair<std::string, std::string>;

/// An image with the names of its channels as the file gives them.
struct NamedImage {
  Image image;
  std::vector<std::string> channel_names;
  /// The file's string attributes whose name starts with "envmap:", as written by write_image.
  std::vector<ImageAttribute> attributes;
};

/// How write_image stores one EXR channel. Int32: an EXR UINT channel holding the two's-complement
/// bits of a signed 32-bit integer (OpenEXR has no signed integer type), so -1 is stored as
/// 0xFFFFFFFF; the values must be whole numbers in [-2^31, 2^31). read_image returns them signed.
enum class ChannelType { Float, Int32 };

/// read_image(), also returning the channel names (e.g. EXR AOV layers "depth.Z").
NamedImage read_image_with_names(const std::string& path);

/// Writes `image` to `path`, the format chosen by the extension. `channel_names` (optional, one
/// per channel, distinct) names EXR channels, e.g. {"R","G","B","depth.Z"}; other formats take
/// none. `channel_types` (optional, one per channel; EXR only) stores channels as integers, and
/// `attributes` (EXR only; names start with "envmap:") are written into the header. A channel
/// count the format cannot hold (see above), names, types or attributes for a non-EXR file, or
/// an Int32 channel holding a value that is not a whole number in int32 range, throw
/// InvalidArgument before anything is written. Throws IoError naming the path if the folder is
/// missing or unwritable or the write fails; the destination is then untouched and no
/// temporary file remains.
void write_image(const std::string& path, const Image& image,
                 const std::vector<std::string>& channel_names = {}, const ToneMap& tonemap = {},
                 const std::vector<ChannelType>& channel_types = {},
                 const std::vector<ImageAttribute>& attributes = {});

/// True if write_image stores linear floats for the extension of `path` (EXR, HDR, TIFF), false
/// for the 8-bit sRGB formats (PNG, JPEG, BMP). A TIFF read may still be 8-bit: this is about
/// what envmap writes. Throws InvalidArgument for an unsupported extension.
bool is_linear_format(const std::string& path);

}  // namespace envmap
