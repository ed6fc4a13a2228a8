#include "envmap/image/finite.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "envmap/core/error.h"
#include "envmap/core/parallel.h"

namespace envmap {

namespace {

// all_finite over chunks on every core: a map's constructor checks tens of megabytes, and a
// single thread made that a serial part of every conversion (1.5-2 ms of a 2048 x 1024 map's).
bool all_finite_parallel(const float* values, std::size_t count) {
  constexpr std::size_t kChunk = std::size_t(1) << 18;  // 1 MiB of floats
  if (count <= kChunk) return all_finite(values, count);
  std::atomic<bool> finite{true};
  parallel_for(count, kChunk, 0, [&](std::size_t begin, std::size_t end) {
    if (!all_finite(values + begin, end - begin)) finite.store(false, std::memory_order_relaxed);
  });
  return finite.load();
}

}  // namespace

// No value has all exponent bits set (infinite or NaN): integer operations on the bits, which the
// compiler vectorises (std::isfinite's float compares in a branchy loop ran at ~1 ns a value, as
// long as a whole conversion's output took to check).
bool all_finite(const float* values, std::size_t count) {
  constexpr std::uint32_t kExponent = 0x7f800000u;
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, values + i, sizeof bits);
    bad |= (bits & kExponent) == kExponent ? 1u : 0u;
  }
  return bad == 0;
}

NonFinite find_non_finite(const float* values, std::size_t count) {
  NonFinite found;
  if (all_finite_parallel(values, count)) return found;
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
