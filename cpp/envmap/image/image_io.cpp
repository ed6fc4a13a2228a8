#include "envmap/image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/memory_budget.h"
#include "envmap/core/name_table.h"
#include "envmap/image/srgb.h"
#include "envmap/image/srgb_codes.h"

namespace envmap {
namespace {

namespace fs = std::filesystem;

enum class Format { Exr, Hdr, Png, Jpeg, Tiff, Bmp };
// File extensions (lower case) -> format; several extensions may name one format.
constexpr NameTable<Format, 8> kExtensions{"image file extension",
                                           {{{".exr", Format::Exr},
                                             {".hdr", Format::Hdr},
                                             {".png", Format::Png},
                                             {".jpg", Format::Jpeg},
                                             {".jpeg", Format::Jpeg},
                                             {".tif", Format::Tiff},
                                             {".tiff", Format::Tiff},
                                             {".bmp", Format::Bmp}}}};
// OpenImageIO's writer for each format.
constexpr NameTable<Format, 6> kWriters{"image format",
                                        {{{"openexr", Format::Exr},
                                          {"hdr", Format::Hdr},
                                          {"png", Format::Png},
                                          {"jpeg", Format::Jpeg},
                                          {"tiff", Format::Tiff},
                                          {"bmp", Format::Bmp}}}};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return s;
}

std::string extension_of(const std::string& path) { return lower(fs::path(path).extension().string()); }

void check_no_nul(const std::string& path) {
  // The C string OpenImageIO gets would end at the NUL: it would read or write another file.
  if (const std::size_t nul = path.find('\0'); nul != std::string::npos) {
    throw InvalidArgument(concat("'", path.substr(0, nul), "\\0...': a file path cannot contain a NUL character"));
  }
}

// Writing chooses the format by extension.
Format format_of(const std::string& path) {
  check_no_nul(path);
  const std::string ext = extension_of(path);
  if (!kExtensions.contains(ext)) {
    throw InvalidArgument(concat(path, ": unsupported image file extension '", ext, "'; supported: ",
                                 join(kExtensions.names(), ", ")));
  }
  return kExtensions.parse(ext);
}

const char* format_name(Format f) { return kWriters.name(f); }

// OpenImageIO messages can span lines; the CLI promises one line per error.
std::string one_line(std::string message) {
  std::replace(message.begin(), message.end(), '\n', ' ');
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? std::string("unknown OpenImageIO error") : message;
}

// ---- reading ----

enum class Transfer { Linear, Srgb, Gamma };

struct Decoding {
  Transfer transfer = Transfer::Srgb;
  double gamma = 1.0;
};

// Float data is linear whatever its tag (the contract: EXR, HDR, float TIFF stay linear).
// Integer data follows the colour space OpenImageIO reports: names that say linear
// ("Linear", "lin_srgb", "lin_rec709", "scene_linear") are kept as they are; "GammaX.Y" or
// "gXY_..." (a PNG gAMA chunk without sRGB) is decoded with the power law of oiio:Gamma; everything
// else, including "sRGB" and no tag at all, is decoded with the sRGB curve.
Decoding decoding_of(const OIIO::ImageSpec& spec) {
  if (spec.format.is_floating_point()) return {Transfer::Linear, 1.0};
  const std::string cs = lower(std::string(spec.get_string_attribute("oiio:ColorSpace")));
  if (cs.find("linear") != std::string::npos || cs.rfind("lin_", 0) == 0) return {Transfer::Linear, 1.0};
  // OpenImageIO 2.x says "Gamma2.2", 3.x "g22_rec709".
  const bool short_name = cs.size() >= 3 && cs[0] == 'g' && std::isdigit((unsigned char)cs[1]) &&
                          std::isdigit((unsigned char)cs[2]);
  if (cs.rfind("gamma", 0) == 0 || short_name) {
    double gamma = spec.get_float_attribute("oiio:Gamma", 0.0f);
    if (!(gamma > 0.0) && short_name) gamma = (cs[1] - '0') + (cs[2] - '0') / 10.0;
    if (gamma > 0.0) return {std::abs(gamma - 1.0) < 1e-6 ? Transfer::Linear : Transfer::Gamma, gamma};
  }
  return {Transfer::Srgb, 1.0};
}

double decode_value(double v, const Decoding& d) {
  switch (d.transfer) {
    case Transfer::Linear:
      return v;
    case Transfer::Srgb:
      return srgb_to_linear(v);
    case Transfer::Gamma:
      return std::pow(v, d.gamma);
  }
  return v;
}

template <typename T>
void decode_integer(const std::vector<T>& raw, const std::vector<float>& table, int alpha, Image& image) {
  const int c = image.channels();
  float* out = image.data();
  const float scale = 1.0f / float(table.size() - 1);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    // Alpha is coverage, never colour-encoded.
    out[i] = int(i % std::size_t(c)) == alpha ? float(raw[i]) * scale : table[raw[i]];
  }
}

template <typename T>
std::vector<float> build_table(const Decoding& d) {
  const std::size_t n = std::size_t(1) << (8 * sizeof(T));
  if (d.transfer == Transfer::Srgb) {
    if constexpr (sizeof(T) == 1)
      return {srgb_decode_table_8().begin(), srgb_decode_table_8().end()};
    else
      return srgb_decode_table_16();
  }
  std::vector<float> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = float(decode_value(double(k) / double(n - 1), d));
  return t;
}

template <typename T>
void read_integer(OIIO::ImageInput& in, OIIO::TypeDesc type, const Decoding& d, const std::string& path,
                  Image& image) {
  std::vector<T> raw(image.size());
  if (!in.read_image(0, 0, 0, image.channels(), type, raw.data())) {
    throw IoError(concat(path, ": cannot decode image: ", one_line(in.geterror())));
  }
  decode_integer(raw, build_table<T>(d), in.spec().alpha_channel, image);
}

}  // namespace

Image read_image(const std::string& path) { return read_image_with_names(path).image; }

NamedImage read_image_with_names(const std::string& path) {
  // Reading goes by content: any file OpenImageIO opens (maketx's .tx, a TIFF by any name).
  check_no_nul(path);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw FileNotFound(concat(path, ": no such file"));
  if (fs::is_directory(status)) throw IoError(concat(path, ": is a folder, not an image file"));

  // Alpha is returned as stored: without this hint OpenImageIO premultiplies PNG's straight alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw IoError(concat(path, ": cannot read image: ", one_line(OIIO::geterror())));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.deep || spec.depth > 1) throw IoError(concat(path, ": deep and volume images are not supported"));
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) {
    throw IoError(
        concat(path, ": image has no pixels (", spec.width, "x", spec.height, "x", spec.nchannels, ")"));
  }
  // A corrupt header can claim any size; refuse before allocating rather than fail in bad_alloc.
  constexpr double kMaxValues = double(std::size_t(1) << 31);  // 8 GiB of floats
  if (double(spec.width) * spec.height * spec.nchannels > kMaxValues) {
    throw IoError(concat(path, ": image of ", spec.width, "x", spec.height, "x", spec.nchannels,
                         " values is larger than envmap reads (2^31 values)"));
  }
  check_allocation(double(spec.width) * spec.height * spec.nchannels * sizeof(float),
                   concat(path, ": reading its ", spec.width, "x", spec.height, "x", spec.nchannels, " values"));
  NamedImage result{Image(spec.width, spec.height, spec.nchannels), spec.channelnames, {}};
  Image& image = result.image;
  const Decoding decoding = decoding_of(spec);
  const OIIO::TypeDesc::BASETYPE base = OIIO::TypeDesc::BASETYPE(spec.format.basetype);
  if (base == OIIO::TypeDesc::UINT8) {
    read_integer<std::uint8_t>(*in, OIIO::TypeDesc::UINT8, decoding, path, image);
  } else if (base == OIIO::TypeDesc::UINT16) {
    read_integer<std::uint16_t>(*in, OIIO::TypeDesc::UINT16, decoding, path, image);
  } else if (std::string(in->format_name()) == "openexr") {  // by content, not by the name
    // Float channels as stored; 32-bit integer (UINT) channels as the int32 their bits hold.
    // All channels in one read (one decode); the integer ones are then read again on their own.
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data())) {
      throw IoError(concat(path, ": cannot decode image: ", one_line(in->geterror())));
    }
    std::vector<std::uint32_t> integers;
    for (int c = 0; c < spec.nchannels; ++c) {
      float* first = image.data() + c;
      if (spec.channelformat(c).basetype == OIIO::TypeDesc::UINT32) {
        integers.resize(image.pixel_count());
        if (!in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::UINT32, integers.data())) {
          throw IoError(concat(path, ": cannot decode image: ", one_line(in->geterror())));
        }
        for (std::size_t i = 0; i < integers.size(); ++i) {
          std::int32_t value = 0;
          std::memcpy(&value, &integers[i], sizeof(value));
          first[i * std::size_t(spec.nchannels)] = float(value);
        }
      }
    }
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
      const std::string name = p.name().string();
      if (name.rfind("envmap:", 0) == 0 && p.type() == OIIO::TypeDesc::STRING) {
        result.attributes.emplace_back(name, p.get_string());
      }
    }
  } else {
    // Float files and the rare other integer widths: OpenImageIO converts to float, normalising
    // integers to [0, 1]; only the latter still need decoding.
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data())) {
      throw IoError(concat(path, ": cannot decode image: ", one_line(in->geterror())));
    }
    if (decoding.transfer != Transfer::Linear) {
      for (std::size_t i = 0; i < image.size(); ++i) {
        if (int(i % std::size_t(spec.nchannels)) != spec.alpha_channel) {
          image.data()[i] = float(decode_value(image.data()[i], decoding));
        }
      }
    }
  }
  // Some readers (JPEG, PNG) report truncation only as an error left on the input.
  if (in->has_error()) throw IoError(concat(path, ": cannot decode image: ", one_line(in->geterror())));
  in->close();
  return result;
}

// ---- writing ----

namespace {

void check_channels(const std::string& path, Format f, int channels) {
  auto fail = [&](const char* accepted) {
    throw InvalidArgument(
        concat(path, ": cannot store ", channels, " channels in this format; it accepts ", accepted));
  };
  switch (f) {
    case Format::Png:
      if (channels > 4) fail("1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA)");
      break;
    case Format::Bmp:
      if (channels != 1 && channels != 3 && channels != 4) fail("1 (grey), 3 (RGB) or 4 (RGBA)");
      break;
    case Format::Jpeg:
      if (channels != 1 && channels != 3) fail("1 (grey) or 3 (RGB)");
      break;
    case Format::Hdr:
      if (channels != 1 && channels != 3) fail("3 (RGB) or 1 (grey, stored as RGB)");
      break;
    case Format::Exr:
    case Format::Tiff:
      break;
  }
}

std::vector<std::string> default_channel_names(int channels) {
  switch (channels) {
    case 1:
      return {"Y"};
    case 2:
      return {"Y", "A"};
    case 3:
      return {"R", "G", "B"};
    default:
      break;
  }
  std::vector<std::string> names{"R", "G", "B", "A"};
  for (int c = 4; c < channels; ++c) names.push_back(concat("channel", c));
  return names;
}

void check_channel_names(const std::string& path, Format f, int channels,
                         const std::vector<std::string>& names) {
  if (names.empty()) return;
  if (f != Format::Exr) throw InvalidArgument(concat(path, ": only EXR files store channel names"));
  if (int(names.size()) != channels) {
    throw InvalidArgument(
        concat(path, ": got ", names.size(), " channel names for an image of ", channels, " channels"));
  }
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (n.empty()) throw InvalidArgument(concat(path, ": channel names must not be empty"));
    if (!seen.insert(n).second) throw InvalidArgument(concat(path, ": channel name '", n, "' appears twice"));
  }
}

// True if any channel is Int32; throws for types that do not fit the file or the values.
bool check_channel_types(const std::string& path, Format f, const Image& image,
                         const std::vector<std::string>& names, const std::vector<ChannelType>& types) {
  if (types.empty()) return false;
  if (f != Format::Exr) throw InvalidArgument(concat(path, ": only EXR files store integer channels"));
  const int channels = image.channels();
  if (int(types.size()) != channels) {
    throw InvalidArgument(
        concat(path, ": got ", types.size(), " channel types for an image of ", channels, " channels"));
  }
  bool any = false;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const std::size_t c = i % std::size_t(channels);
    if (types[c] != ChannelType::Int32) continue;
    any = true;
    const float v = image.data()[i];
    if (!(v == std::floor(v) && v >= -2147483648.0f && v < 2147483648.0f)) {
      const std::string name = names.empty() ? default_channel_names(channels)[c] : names[c];
      throw InvalidArgument(concat(path, ": integer channel '", name, "' holds ", v,
                                   ", expected a whole number in [-2^31, 2^31)"));
    }
  }
  return any;
}

void check_attributes(const std::string& path, Format f, const std::vector<ImageAttribute>& attributes) {
  if (attributes.empty()) return;
  if (f != Format::Exr) throw InvalidArgument(concat(path, ": only EXR files store envmap attributes"));
  for (const ImageAttribute& a : attributes) {
    if (a.first.rfind("envmap:", 0) != 0) {
      throw InvalidArgument(concat(path, ": attribute '", a.first, "' must start with \"envmap:\""));
    }
  }
}

// Deletes the temporary file on every exit path that did not rename it.
class TempFile {
 public:
  explicit TempFile(fs::path path) : m_path(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (m_armed) {
      std::error_code ec;
      fs::remove(m_path, ec);
    }
  }
  const fs::path& path() const { return m_path; }
  void release() { m_armed = false; }

 private:
  fs::path m_path;
  bool m_armed = true;
};

fs::path temp_path_for(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Same folder (so the rename cannot cross file systems) and same extension.
  return target.parent_path() / concat(".", target.filename().string(), ".tmp-", ::getpid(), "-", counter++,
                                       target.extension().string());
}

}  // namespace

void write_image(const std::string& path, const Image& image, const std::vector<std::string>& channel_names,
                 const ToneMap& tonemap, const std::vector<ChannelType>& channel_types,
                 const std::vector<ImageAttribute>& attributes) {
  const Format f = format_of(path);
  if (image.empty()) throw InvalidArgument(concat(path, ": cannot write an empty image"));
  const int c = image.channels();
  check_channels(path, f, c);
  check_channel_names(path, f, c, channel_names);
  const bool integers = check_channel_types(path, f, image, channel_names, channel_types);
  check_attributes(path, f, attributes);

  const fs::path target = fs::absolute(fs::path(path));
  const fs::path folder = target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(concat(path, ": cannot write: folder '", folder.string(),
                         fs::exists(folder, ec) ? "' is not a folder" : "' does not exist"));
  }

  // Pixels as the file stores them: 8-bit sRGB for PNG/JPEG/BMP, float32 otherwise (EXR in
  // full float rather than half, so what is written reads back bit-exact).
  const bool eight_bit = f == Format::Png || f == Format::Jpeg || f == Format::Bmp;
  const int file_channels = f == Format::Hdr ? 3 : c;
  OIIO::ImageSpec spec(image.width(), image.height(), file_channels,
                       eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.channelnames = channel_names.empty() ? default_channel_names(file_channels) : channel_names;
  spec.alpha_channel = -1;
  for (int k = 0; k < file_channels; ++k) {
    if (spec.channelnames[std::size_t(k)] == "A") spec.alpha_channel = k;
  }
  std::vector<std::uint8_t> bytes;
  std::vector<float> grey_as_rgb;
  const void* pixels = image.data();
  // The values are written as given: this stops OpenImageIO dividing colour by alpha for PNG.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (eight_bit) {
    spec.attribute("oiio:ColorSpace", "sRGB");
    // The default (exposure 0, clip) is what the 8-bit encoding does anyway: no copy then.
    const bool identity = !tonemap.auto_exposure && tonemap.exposure == 0.0f && tonemap.curve == ToneCurve::Clip;
    const Image mapped = identity ? Image() : tone_mapped(image, tonemap);
    const float* values = identity ? image.data() : mapped.data();
    bytes.resize(image.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const float v = values[i];
      bytes[i] = int(i % std::size_t(c)) == spec.alpha_channel ? encode_linear_8(v) : encode_srgb_8(v);
    }
    pixels = bytes.data();
  } else if (f == Format::Hdr && c == 1) {
    grey_as_rgb.resize(image.pixel_count() * 3);
    for (std::size_t i = 0; i < grey_as_rgb.size(); ++i) grey_as_rgb[i] = image.data()[i / 3];
    pixels = grey_as_rgb.data();
  }
  std::vector<std::uint32_t> mixed;
  if (integers) {
    // Native per-channel layout: every channel is 4 bytes, float32 bits or int32 bits.
    spec.channelformats.clear();
    for (int k = 0; k < c; ++k) {
      spec.channelformats.push_back(channel_types[std::size_t(k)] == ChannelType::Int32 ? OIIO::TypeDesc::UINT32
                                                                                       : OIIO::TypeDesc::FLOAT);
    }
    mixed.resize(image.size());
    for (std::size_t i = 0; i < mixed.size(); ++i) {
      const float v = image.data()[i];
      if (channel_types[i % std::size_t(c)] == ChannelType::Int32) {
        const std::int32_t whole = std::int32_t(v);
        std::memcpy(&mixed[i], &whole, sizeof(whole));
      } else {
        std::memcpy(&mixed[i], &v, sizeof(v));
      }
    }
    pixels = mixed.data();
  }
  for (const ImageAttribute& a : attributes) spec.attribute(a.first, a.second);
  if (f == Format::Exr) spec.attribute("compression", "zip");

  TempFile temp(temp_path_for(target));
  auto out = OIIO::ImageOutput::create(format_name(f));
  if (!out) throw IoError(concat(path, ": no OpenImageIO writer: ", one_line(OIIO::geterror())));
  if (!out->open(temp.path().string(), spec)) {
    throw IoError(
        concat(path, ": cannot write in folder '", folder.string(), "': ", one_line(out->geterror())));
  }
  if (!out->write_image(integers ? OIIO::TypeDesc(OIIO::TypeDesc::UNKNOWN) : spec.format, pixels) ||
      !out->close()) {
    throw IoError(concat(path, ": cannot write image: ", one_line(out->geterror())));
  }
  out.reset();
  fs::rename(temp.path(), target, ec);
  if (ec) throw IoError(concat(path, ": cannot replace with the written file: ", ec.message()));
  temp.release();
}

bool is_linear_format(const std::string& path) {
  const Format f = format_of(path);
  return f == Format::Exr || f == Format::Hdr || f == Format::Tiff;
}

}  // namespace envmap
