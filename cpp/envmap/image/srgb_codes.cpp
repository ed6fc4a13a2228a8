#include "envmap/image/srgb_codes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "envmap/image/srgb.h"

namespace envmap {

// 8-bit code -> linear, exact curve evaluated once in double.
const std::array<float, 256>& srgb_decode_table_8() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int k = 0; k < 256; ++k) t[std::size_t(k)] = float(srgb_to_linear(k / 255.0));
    return t;
  }();
  return table;
}

const std::vector<float>& srgb_decode_table_16() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int k = 0; k < 65536; ++k) t[std::size_t(k)] = float(srgb_to_linear(k / 65535.0));
    return t;
  }();
  return table;
}

// Code k is the nearest 8-bit sRGB value to linear v exactly when v lies between the linear
// values of the midpoints (k - 0.5)/255 and (k + 0.5)/255, so a binary search over those 255
// midpoints gives round(255 * encode(v)) without evaluating pow per value.
std::uint8_t encode_srgb_8(float v) {
  static const std::array<double, 255> midpoints = [] {
    std::array<double, 255> m{};
    for (int k = 0; k < 255; ++k) m[std::size_t(k)] = srgb_to_linear((k + 0.5) / 255.0);
    return m;
  }();
  if (!(v > 0.0f)) return 0;  // also NaN
  return std::uint8_t(std::upper_bound(midpoints.begin(), midpoints.end(), double(v)) - midpoints.begin());
}

std::uint8_t encode_linear_8(float v) {
  if (!(v > 0.0f)) return 0;
  return v >= 1.0f ? 255 : std::uint8_t(std::lround(double(v) * 255.0));
}

}  // namespace envmap
