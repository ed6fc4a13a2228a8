#pragma once
/// A float image: height rows of width pixels of `channels` floats, row-major, row 0 at the
/// top, channels interleaved — the memory layout of a C-contiguous numpy array of shape
/// (height, width, channels), so the bindings share it without copying.
/// Values are linear (never sRGB-encoded) in memory.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "envmap/core/float_buffer.h"
#include "envmap/core/types.h"
#include "envmap/image/image_source.h"

namespace envmap {

class Image {
 public:
  Image() = default;
  /// Throws InvalidArgument unless width, height and channels are >= 1 and the buffer size
  /// does not overflow.
  Image(int width, int height, int channels, float fill = 0.0f);
  /// An image of that size whose pixels are left unset, for a caller that writes every one
  /// next (a mip level, a conversion's output): no serial zeroing pass (core/float_buffer.h).
  static Image for_overwrite(int width, int height, int channels);

  int width() const { return m_width; }
  int height() const { return m_height; }
  int channels() const { return m_channels; }
  bool empty() const { return m_pixels.empty(); }
  std::size_t pixel_count() const { return std::size_t(m_width) * std::size_t(m_height); }
  std::size_t size() const { return m_pixels.size(); }

  float* data() { return m_pixels.data(); }
  const float* data() const { return m_pixels.data(); }
  /// Pointer to the first channel of pixel (x, y); no bounds check.
  float* pixel(int x, int y) { return m_pixels.data() + index(x, y); }
  const float* pixel(int x, int y) const { return m_pixels.data() + index(x, y); }
  float& at(int x, int y, int c) { return m_pixels[index(x, y) + std::size_t(c)]; }
  float at(int x, int y, int c) const { return m_pixels[index(x, y) + std::size_t(c)]; }

  /// RGB of pixel (x, y): a 1- or 2-channel image reads as grey; extra channels are ignored.
  Color rgb(int x, int y) const {
    const float* p = pixel(x, y);
    return m_channels >= 3 ? Color(p[0], p[1], p[2]) : Color(p[0]);
  }
  /// The file or built-in the pixels were made from, if their maker recorded it (a scene file's
  /// texture, scene_file/sources.h); the scene writer then writes the image by reference. A copy
  /// keeps it, so whoever changes a copy's pixels must clear it (set_source(std::nullopt)).
  const std::optional<ImageSource>& source() const { return m_source; }
  void set_source(std::optional<ImageSource> source) { m_source = std::move(source); }

  /// Writes the first min(3, channels) channels of pixel (x, y).
  void set_rgb(int x, int y, const Color& c) {
    float* p = pixel(x, y);
    p[0] = c.r;
    if (m_channels >= 3) {
      p[1] = c.g;
      p[2] = c.b;
    }
  }

 private:
  std::size_t index(int x, int y) const {
    return (std::size_t(y) * std::size_t(m_width) + std::size_t(x)) * std::size_t(m_channels);
  }

  int m_width = 0;
  int m_height = 0;
  int m_channels = 0;
  FloatBuffer m_pixels;
  std::optional<ImageSource> m_source;
};

}  // namespace envmap
