#include "envmap/image/image.h"

#include <algorithm>
#include <limits>

#include "envmap/core/error.h"
#include "envmap/core/memory_budget.h"

namespace envmap {

namespace {

// width x height x channels after the checks of Image's constructor; throws if they fail.
std::size_t checked_size(int width, int height, int channels) {
  if (width < 1 || height < 1 || channels < 1) {
    throw InvalidArgument(concat("image size must be at least 1x1x1, got width ", width, ", height ",
                                 height, ", channels ", channels));
  }
  check_allocation(double(width) * double(height) * double(channels) * sizeof(float),
                   concat("a ", width, "x", height, "x", channels, " float image"));
  // Guard the multiplication before allocating: a wrapped size would allocate too little.
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (n > std::numeric_limits<std::size_t>::max() / sizeof(float) / std::size_t(channels)) {
    throw InvalidArgument(concat("image of ", width, "x", height, "x", channels, " floats is too large"));
  }
  return n * std::size_t(channels);
}

}  // namespace

Image::Image(int width, int height, int channels, float fill) : Image(for_overwrite(width, height, channels)) {
  std::fill(m_pixels.begin(), m_pixels.end(), fill);
}

Image Image::for_overwrite(int width, int height, int channels) {
  Image image;
  image.m_pixels.resize(checked_size(width, height, channels));
  image.m_width = width;
  image.m_height = height;
  image.m_channels = channels;
  return image;
}

}  // namespace envmap
