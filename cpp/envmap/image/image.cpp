#include "envmap/image/image.h"

#include <limits>

#include "envmap/core/error.h"
#include "envmap/core/memory_budget.h"

namespace envmap {

Image::Image(int width, int height, int channels, float fill) {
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
  m_width = width;
  m_height = height;
  m_channels = channels;
  m_pixels.assign(n * std::size_t(channels), fill);
}

}  // namespace envmap
