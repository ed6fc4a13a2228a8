#pragma once
/// Finding NaN and infinite values in float buffers. Environment maps refuse them at
/// construction (a single NaN texel spreads through every filtered lookup and mip level that
/// touches it, and through every conversion), naming how many there are and where the first is.

#include <cstddef>
#include <string>

#include "envmap/image/image.h"

namespace envmap {

/// The non-finite values of a buffer: how many are NaN and how many infinite, and the index
/// of the first one (meaningful when count() > 0).
struct NonFinite {
  std::size_t nan = 0;
  std::size_t inf = 0;
  std::size_t first = 0;
  float first_value = 0.0f;
  std::size_t count() const { return nan + inf; }
};

NonFinite find_non_finite(const float* values, std::size_t count);

/// True if no value is NaN or infinite (one thread, vectorised).
bool all_finite(const float* values, std::size_t count);

/// Whether a map's constructor checks its values: always, unless the code that made them has just
/// run all_finite() over every value. A conversion does so stretch by stretch as it writes its
/// output, while the stretch is in cache; a second pass over a 2048 x 1024 map's 512^2 faces
/// (19 MB) cost 9 % of the conversion.
enum class FiniteCheck { Check, AlreadyChecked };

/// Throws InvalidArgument "<what>: 3 of 1200 values are not finite (2 NaN, 1 infinite); the
/// first is pixel (x 4, y 3) channel 1 = nan" unless every value of `image` is finite.
void require_finite(const Image& image, const std::string& what);

/// "N of M values are not finite (a NaN, b infinite)": the shared part of the messages above.
std::string describe(const NonFinite& found, std::size_t total);

}  // namespace envmap
