// image_io: round trips per format within each format's stated precision, the sRGB curve at
// published points, decoding of files written by OpenImageIO directly, and every error path.
#include "envmap/image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/image/srgb.h"

namespace envmap {
namespace {

namespace fs = std::filesystem;

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir =
        fs::temp_directory_path() / ("envmap_image_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }

  std::string path(const std::string& name) const { return (m_dir / name).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path m_dir;
};

// Uniform random values in [lo, hi), seeded so failures reproduce.
Image random_image(int w, int h, int c, float lo, float hi, unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  Image image(w, h, c);
  for (std::size_t i = 0; i < image.size(); ++i) image.data()[i] = dist(gen);
  return image;
}

// A smooth, mildly saturated image: what JPEG is designed for.
Image smooth_image(int w, int h) {
  Image image(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float u = (x + 0.5f) / w, v = (y + 0.5f) / h;
      image.set_rgb(x, y, Color(0.2f + 0.6f * u, 0.3f + 0.5f * v, 0.5f + 0.3f * std::sin(3.0f * u + v)));
    }
  }
  return image;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes raw integer codes with OpenImageIO itself (not through envmap), tagging the colour space.
template <typename T>
void write_with_oiio(const std::string& path, int w, int h, int c, const std::vector<T>& codes,
                     OIIO::TypeDesc type, const char* colour_space, float gamma = 0.0f) {
  OIIO::ImageSpec spec(w, h, c, type);
  if (colour_space) spec.attribute("oiio:ColorSpace", colour_space);
  if (gamma > 0.0f) spec.attribute("oiio:Gamma", gamma);
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(type, codes.data()) && out->close())
      << OIIO::geterror();
}

template <typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// ---- the sRGB curve (IEC 61966-2-1) at published points ----

TEST(Srgb, CurveAtKnownPoints) {
  // Exact values of the piecewise definition; 1e-12 is double rounding.
  EXPECT_NEAR(srgb_to_linear(0.0), 0.0, 1e-12);
  EXPECT_NEAR(srgb_to_linear(1.0), 1.0, 1e-12);
  EXPECT_NEAR(linear_to_srgb(0.0), 0.0, 1e-12);
  EXPECT_NEAR(linear_to_srgb(1.0), 1.0, 1e-12);
  EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-12);  // ((0.5 + 0.055) / 1.055)^2.4
  EXPECT_NEAR(linear_to_srgb(0.5), 0.7353569830524495, 1e-12);   // 1.055 * 0.5^(1/2.4) - 0.055
  // The knees: linear toe 0.04045 / 12.92 and 12.92 * 0.0031308.
  EXPECT_NEAR(srgb_to_linear(0.04045), 0.0031308049535603713, 1e-12);
  EXPECT_NEAR(linear_to_srgb(0.0031308), 0.040449936, 1e-12);
  // The two pieces meet to within the standard's rounding of its constants (about 3e-9),
  // which a gamma-2.2 curve would miss by orders of magnitude.
  EXPECT_NEAR(std::pow((0.04045 + 0.055) / 1.055, 2.4), srgb_to_linear(0.04045), 3e-9);
  EXPECT_GT(std::abs(std::pow(0.5, 2.2) - srgb_to_linear(0.5)), 1e-3);
  for (int k = 0; k <= 100; ++k) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(k / 100.0)), k / 100.0, 1e-9);
}

// ---- round trips ----

TEST_F(ImageIoTest, ExrAndTiffRoundTripFloatsExactly) {
  for (const char* name : {"a.exr", "a.tif", "a.TIFF"}) {
    for (int c : {1, 2, 3, 4, 7}) {
      const Image image = random_image(13, 9, c, -2.0f, 50.0f, unsigned(c));
      write_image(path(name), image);
      const Image back = read_image(path(name));
      ASSERT_EQ(back.width(), 13);
      ASSERT_EQ(back.height(), 9);
      ASSERT_EQ(back.channels(), c);
      for (std::size_t i = 0; i < image.size(); ++i) {
        ASSERT_EQ(back.data()[i], image.data()[i]) << name << " channels " << c << " value " << i;
      }
    }
  }
  EXPECT_TRUE(is_linear_format("x.exr") && is_linear_format("x.hdr") && is_linear_format("x.tif"));
  EXPECT_FALSE(is_linear_format("x.png") || is_linear_format("x.JPG") || is_linear_format("x.bmp"));
}

TEST_F(ImageIoTest, ExrKeepsAovChannelNames) {
  const std::vector<std::string> names{"R", "G", "B", "A", "depth.Z", "normal.X", "normal.Y", "normal.Z"};
  const Image image = random_image(5, 4, 8, -1.0f, 1.0f);
  write_image(path("aov.exr"), image, names);
  const NamedImage back = read_image_with_names(path("aov.exr"));
  ASSERT_EQ(back.channel_names.size(), names.size());
  // Channels come back in OpenImageIO's order: match them by name.
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto at = std::find(back.channel_names.begin(), back.channel_names.end(), names[k]);
    ASSERT_NE(at, back.channel_names.end()) << names[k];
    const int j = int(at - back.channel_names.begin());
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 5; ++x) ASSERT_EQ(back.image.at(x, y, j), image.at(x, y, int(k))) << names[k];
    }
  }
}

TEST_F(ImageIoTest, ExrInt32ChannelsAreUintInTheFileAndReadBackSigned) {
  // Channel 0 float, channel 1 int32 with -1, 0, large values; attributes kept.
  Image image(4, 1, 2);
  const float ids[4] = {-1.0f, 0.0f, 7.0f, 2147483520.0f};
  for (int x = 0; x < 4; ++x) {
    image.at(x, 0, 0) = 0.25f * float(x) - 3.5f;
    image.at(x, 0, 1) = ids[x];
  }
  write_image(path("ids.exr"), image, {"depth", "object_id"}, {}, {ChannelType::Float, ChannelType::Int32},
              {{"envmap:aovs", "depth,object_id"}});
  // OpenImageIO itself sees a UINT channel holding the int32 bits.
  auto in = OIIO::ImageInput::open(path("ids.exr"));
  ASSERT_TRUE(in) << OIIO::geterror();
  const int id = in->spec().channelindex("object_id");
  ASSERT_GE(id, 0);
  EXPECT_EQ(in->spec().channelformat(id).basetype, OIIO::TypeDesc::UINT32);
  std::vector<std::uint32_t> raw(4);
  ASSERT_TRUE(in->read_image(0, 0, id, id + 1, OIIO::TypeDesc::UINT32, raw.data()));
  EXPECT_EQ(raw[0], 0xFFFFFFFFu);
  EXPECT_EQ(raw[2], 7u);
  in->close();

  const NamedImage back = read_image_with_names(path("ids.exr"));
  ASSERT_EQ(back.channel_names, (std::vector<std::string>{"depth", "object_id"}));
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(back.image.at(x, 0, 0), image.at(x, 0, 0));
    EXPECT_EQ(back.image.at(x, 0, 1), ids[x]);
  }
  ASSERT_EQ(back.attributes.size(), 1u);
  EXPECT_EQ(back.attributes[0].first, "envmap:aovs");
  EXPECT_EQ(back.attributes[0].second, "depth,object_id");
}

TEST_F(ImageIoTest, Int32ChannelsAndAttributesAreCheckedBeforeWriting) {
  Image image(2, 1, 1);
  image.at(0, 0, 0) = 1.5f;
  EXPECT_NE(message_of([&] { write_image(path("a.exr"), image, {"label"}, {}, {ChannelType::Int32}); })
                .find("integer channel 'label' holds 1.5"),
            std::string::npos);
  image.at(0, 0, 0) = 1.0f;
  EXPECT_NE(message_of([&] { write_image(path("a.png"), image, {}, {}, {ChannelType::Int32}); })
                .find("only EXR files store integer channels"),
            std::string::npos);
  EXPECT_NE(message_of([&] { write_image(path("a.exr"), image, {}, {}, {ChannelType::Int32, ChannelType::Float}); })
                .find("2 channel types for an image of 1 channels"),
            std::string::npos);
  EXPECT_NE(message_of([&] { write_image(path("a.exr"), image, {}, {}, {}, {{"owner", "x"}}); })
                .find("must start with \"envmap:\""),
            std::string::npos);
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, HdrRoundTripWithinRgbePrecision) {
  // RGBE stores 8-bit mantissas under the exponent e of the largest channel m (m in
  // [2^(e-1), 2^e)); a mantissa step is 2^(e-8) <= m / 128, and OpenImageIO's decoder truncates,
  // so every channel is within m / 128 of what was written (relative precision ~1/256 to 1/128).
  const Image image = random_image(11, 7, 3, 0.001f, 1000.0f);
  write_image(path("a.hdr"), image);
  const Image back = read_image(path("a.hdr"));
  ASSERT_EQ(back.channels(), 3);
  for (int y = 0; y < 7; ++y) {
    for (int x = 0; x < 11; ++x) {
      const Color a = image.rgb(x, y), b = back.rgb(x, y);
      const float m = std::max({a.r, a.g, a.b});
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(b[c], a[c], m / 128.0f) << "pixel " << x << "," << y;
    }
  }
  // One channel is written as grey RGB.
  const Image grey = random_image(3, 2, 1, 0.5f, 2.0f);
  write_image(path("g.hdr"), grey);
  const Image g = read_image(path("g.hdr"));
  ASSERT_EQ(g.channels(), 3);
  EXPECT_EQ(g.at(1, 1, 0), g.at(1, 1, 2));
  EXPECT_NEAR(g.at(1, 1, 0), grey.at(1, 1, 0), grey.at(1, 1, 0) / 128.0f);
}

// 8-bit formats: the stored code is the nearest sRGB code, so in sRGB space the read value is
// within half a code (0.5/255) of the clamped input; 1e-4 codes cover float32 storage.
TEST_F(ImageIoTest, EightBitRoundTripWithinHalfACodeInSrgb) {
  for (const char* name : {"a.png", "a.bmp"}) {
    for (int c : {1, 3, 4}) {
      const Image image = random_image(17, 9, c, -0.2f, 1.2f, unsigned(c) + 10);
      write_image(path(name), image);
      const Image back = read_image(path(name));
      ASSERT_EQ(back.channels(), c) << name;
      for (std::size_t i = 0; i < image.size(); ++i) {
        const double v = std::clamp(double(image.data()[i]), 0.0, 1.0);
        const bool alpha = c == 4 && i % 4 == 3;  // linear 8-bit, not sRGB
        const double want = alpha ? v : linear_to_srgb(v),
                     got = alpha ? back.data()[i] : linear_to_srgb(back.data()[i]);
        ASSERT_NEAR(got * 255.0, want * 255.0, 0.5 + 1e-4) << name << " channels " << c << " value " << i;
      }
    }
  }
}

TEST_F(ImageIoTest, PngGreyAlphaKeepsStraightAlpha) {
  Image image(2, 1, 2);
  image.at(0, 0, 0) = 0.5f;
  image.at(0, 0, 1) = 0.25f;  // a premultiplying reader would return 0.125 colour
  image.at(1, 0, 0) = 1.0f;
  image.at(1, 0, 1) = 0.0f;  // an unpremultiplying writer would lose this colour
  write_image(path("ga.png"), image);
  const Image back = read_image(path("ga.png"));
  EXPECT_NEAR(back.at(0, 0, 0), srgb_to_linear(std::round(linear_to_srgb(0.5) * 255) / 255), 1e-6);
  EXPECT_NEAR(back.at(0, 0, 1), 64.0 / 255.0, 1e-6);  // round(0.25 * 255) = 64
  EXPECT_NEAR(back.at(1, 0, 0), 1.0, 1e-6);
  EXPECT_EQ(back.at(1, 0, 1), 0.0f);
}

TEST_F(ImageIoTest, EightBitClampsOutOfRangeAndNan) {
  Image image(4, 1, 1);
  image.at(0, 0, 0) = -3.0f;
  image.at(1, 0, 0) = 7.0f;
  image.at(2, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  image.at(3, 0, 0) = std::numeric_limits<float>::infinity();
  write_image(path("c.png"), image);
  const Image back = read_image(path("c.png"));
  EXPECT_EQ(back.at(0, 0, 0), 0.0f);
  EXPECT_EQ(back.at(1, 0, 0), 1.0f);
  EXPECT_EQ(back.at(2, 0, 0), 0.0f);
  EXPECT_EQ(back.at(3, 0, 0), 1.0f);
}

TEST_F(ImageIoTest, JpegRoundTripOnASmoothImage) {
  // JPEG is lossy (DCT quantisation, chroma subsampling). On a smooth image at OpenImageIO's
  // default quality we require, in 8-bit sRGB codes: mean error <= 1.5 and no value off by more
  // than 8 (measured with libjpeg-turbo: mean 0.58, max 3.3 on this image; the margin allows
  // other encoder versions).
  const Image image = smooth_image(96, 64);
  write_image(path("a.jpg"), image);
  const Image back = read_image(path("a.jpg"));
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const double d = std::abs(linear_to_srgb(back.data()[i]) - linear_to_srgb(image.data()[i])) * 255.0;
    sum += d;
    worst = std::max(worst, d);
  }
  EXPECT_LE(sum / double(image.size()), 1.5);
  EXPECT_LE(worst, 8.0);
  write_image(path("g.jpeg"), random_image(8, 8, 1, 0.0f, 1.0f));
  EXPECT_EQ(read_image(path("g.jpeg")).channels(), 1);
}

// ---- decoding files written by OpenImageIO directly ----

TEST_F(ImageIoTest, DecodesEveryEightBitCodeWithTheSrgbCurve) {
  std::vector<std::uint8_t> codes(256);
  for (int k = 0; k < 256; ++k) codes[std::size_t(k)] = std::uint8_t(k);
  write_with_oiio(path("ramp.png"), 256, 1, 1, codes, OIIO::TypeDesc::UINT8, "sRGB");
  write_with_oiio(path("ramp.tif"), 256, 1, 1, codes, OIIO::TypeDesc::UINT8, nullptr);
  for (const char* name : {"ramp.png", "ramp.tif"}) {
    const Image back = read_image(path(name));
    for (int k = 0; k < 256; ++k)
      ASSERT_NEAR(back.at(k, 0, 0), srgb_to_linear(k / 255.0), 1e-7) << name << " " << k;
  }
}

TEST_F(ImageIoTest, DecodesSixteenBitFilesWithTheSrgbCurve) {
  std::vector<std::uint16_t> codes;
  for (int k = 0; k < 65536; k += 257) codes.push_back(std::uint16_t(k));
  codes.push_back(1000);  // in the linear toe: 1000/65535 < 0.04045
  const int n = int(codes.size());
  for (const char* name : {"w.png", "w.tif"}) {
    write_with_oiio(path(name), n, 1, 1, codes, OIIO::TypeDesc::UINT16, "sRGB");
    const Image back = read_image(path(name));
    for (int k = 0; k < n; ++k) {
      ASSERT_NEAR(back.at(k, 0, 0), srgb_to_linear(codes[std::size_t(k)] / 65535.0), 1e-7)
          << name << " " << k;
    }
  }
}

TEST_F(ImageIoTest, HonoursADeclaredLinearOrGammaColourSpace) {
  std::vector<std::uint8_t> codes{0, 64, 128, 255};
  write_with_oiio(path("lin.png"), 4, 1, 1, codes, OIIO::TypeDesc::UINT8, "Linear");
  const Image lin = read_image(path("lin.png"));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(lin.at(k, 0, 0), codes[std::size_t(k)] / 255.0, 1e-7);
  // A PNG with a gAMA chunk of 1/2.2 and no sRGB chunk.
  write_with_oiio(path("gamma.png"), 4, 1, 1, codes, OIIO::TypeDesc::UINT8, "Gamma2.2", 2.2f);
  const Image g = read_image(path("gamma.png"));
  // gAMA stores 1/2.2 with 5 decimals, hence 1e-4.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(g.at(k, 0, 0), std::pow(codes[std::size_t(k)] / 255.0, 2.2), 1e-4);
}

// ---- errors ----

TEST_F(ImageIoTest, MissingFileIsFileNotFoundNamingThePath) {
  const std::string p = path("nope.exr");
  EXPECT_THROW(read_image(p), FileNotFound);
  EXPECT_NE(message_of([&] { read_image(p); }).find(p), std::string::npos);
  EXPECT_THROW(read_image(m_dir.string() + "/folder.png"), FileNotFound);
  fs::create_directory(path("folder.png"));
  EXPECT_THROW(read_image(path("folder.png")), IoError);
}

TEST_F(ImageIoTest, EmptyCorruptAndTruncatedFilesAreIoErrors) {
  const Image image = smooth_image(48, 32);
  for (const char* ext : {".exr", ".hdr", ".png", ".jpg", ".tif", ".bmp"}) {
    write_image(path(std::string("good") + ext), image);
    const std::string bytes = read_bytes(path(std::string("good") + ext));
    const std::vector<std::pair<std::string, std::string>> bad{
        {"empty", ""},
        {"garbage", std::string(600, '\x5a')},
        {"truncated", bytes.substr(0, bytes.size() / 2)},
    };
    for (const auto& [kind, content] : bad) {
      const std::string p = path(kind + ext);
      write_bytes(p, content);
      const std::string msg = message_of([&] {
        try {
          read_image(p);
        } catch (const FileNotFound&) {
          throw std::runtime_error("FileNotFound is the wrong type");
        } catch (const IoError&) {
          throw;
        } catch (const std::exception& e) {
          throw std::runtime_error(std::string("wrong type: ") + e.what());
        }
      });
      EXPECT_EQ(msg.rfind(p + ": cannot", 0), 0u) << kind << ext << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

TEST_F(ImageIoTest, AbsurdSizeInAHeaderIsAnIoErrorNotAnAllocation) {
  // A valid Radiance header claiming 100000 x 100000 pixels (3e10 values), and no pixels.
  write_bytes(path("huge.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n");
  const std::string msg = message_of([&] { read_image(path("huge.hdr")); });
  EXPECT_NE(msg.find("larger than envmap reads"), std::string::npos) << msg;
  EXPECT_THROW(read_image(path("huge.hdr")), IoError);
}

TEST_F(ImageIoTest, UnsupportedExtensionListsTheSupportedOnes) {
  const Image image(2, 2, 3);
  for (const std::string name : {"a.gif", "a", "a.exr.bak"}) {
    const std::string msg = message_of([&] { write_image(path(name), image); });
    EXPECT_NE(msg.find(".exr, .hdr, .png, .jpg, .jpeg, .tif, .tiff, .bmp"), std::string::npos) << msg;
    EXPECT_THROW(write_image(path(name), image), InvalidArgument);
    EXPECT_THROW(read_image(path(name)), FileNotFound);  // reading goes by content, not by extension
  }
  EXPECT_THROW(is_linear_format("a.gif"), InvalidArgument);
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, ChannelCountsAndNamesTheFormatCannotHoldAreRejected) {
  const std::vector<std::pair<std::string, int>> bad{{"a.png", 5}, {"a.bmp", 2}, {"a.jpg", 4},
                                                     {"a.jpg", 2}, {"a.hdr", 4}, {"a.hdr", 2}};
  for (const auto& [name, c] : bad)
    EXPECT_THROW(write_image(path(name), Image(2, 2, c)), InvalidArgument) << name << c;
  EXPECT_THROW(write_image(path("n.png"), Image(2, 2, 3), {"R", "G", "B"}), InvalidArgument);
  EXPECT_THROW(write_image(path("n.exr"), Image(2, 2, 3), {"R", "G"}), InvalidArgument);
  EXPECT_THROW(write_image(path("n.exr"), Image(2, 2, 2), {"R", "R"}), InvalidArgument);
  EXPECT_THROW(write_image(path("n.exr"), Image()), InvalidArgument);
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, MissingFolderIsIoErrorNamingIt) {
  const std::string folder = path("no/such/folder");
  const std::string msg = message_of([&] { write_image(folder + "/a.exr", Image(2, 2, 3)); });
  EXPECT_NE(msg.find("folder '" + folder + "' does not exist"), std::string::npos) << msg;
  EXPECT_THROW(write_image(folder + "/a.png", Image(2, 2, 3)), IoError);
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, FailedWritesLeaveNoFileAndNoTemporary) {
  const Image image = smooth_image(8, 8);
  // The rename fails: the destination is a folder.
  fs::create_directory(path("dest.exr"));
  EXPECT_THROW(write_image(path("dest.exr"), image), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"dest.exr"});
  EXPECT_TRUE(fs::is_empty(path("dest.exr")));
  // OpenImageIO cannot create the file: the temporary name exceeds NAME_MAX (255) while the
  // destination's does not.
  const std::string long_name = std::string(240, 'x') + ".png";
  EXPECT_THROW(write_image(path(long_name), image), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"dest.exr"});
  // A rejected write leaves an existing destination byte for byte as it was.
  write_image(path("keep.png"), image);
  const std::string before = read_bytes(path("keep.png"));
  EXPECT_THROW(write_image(path("keep.png"), Image(2, 2, 5)), InvalidArgument);
  EXPECT_EQ(read_bytes(path("keep.png")), before);
  // A successful overwrite replaces it and leaves nothing else behind.
  write_image(path("keep.png"), random_image(3, 3, 3, 0.0f, 1.0f));
  EXPECT_EQ(read_image(path("keep.png")).width(), 3);
  EXPECT_EQ(listing(), (std::vector<std::string>{"dest.exr", "keep.png"}));
}

}  // namespace
}  // namespace envmap
