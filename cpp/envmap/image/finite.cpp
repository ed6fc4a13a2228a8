#include "envmap/image/finite.h"

#include <cmath>

#include "envmap/core/error.h"

namespace envmap {

NonFinite find_non_finite(const float* values, std::size_t count) {
  NonFinite found;
  for (std::size_t i = 0; i < count; ++i) {
    const float v = values[i];
    if (std::isfinite(v)) continue;
    if (found.count() == 0) {
      found.first = i;
      found.first_value = v;
    }
    (std::isnan(v) ? found.nan : found.inf) += 1;
  }
  return found;
}

std::string describe(const NonFinite& found, std::size_t total) {
  return concat(found.count(), " of ", total, " values are not finite (", found.nan, " NaN, ", found.inf,
                " infinite)");
}

void require_finite(const Image& image, const std::string& what) {
  const NonFinite found = find_non_finite(image.data(), image.size());
  if (found.count() == 0) return;
  const std::size_t c = std::size_t(image.channels()), pixel = found.first / c;
  const std::size_t w = std::size_t(image.width());
  throw InvalidArgument(concat(what, ": ", describe(found, image.size()), "; the first is pixel (x ",
                               pixel % w, ", y ", pixel / w, ") channel ", found.first % c, " = ",
                               found.first_value));
}

}  // namespace envmap
