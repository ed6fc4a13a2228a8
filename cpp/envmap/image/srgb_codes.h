#pragma once
/// Integer codes <-> linear values through the exact sRGB curve (srgb.h): the tables image
/// files are decoded with and the 8-bit encoding they are written with.

#include <array>
#include <cstdint>
#include <vector>

namespace envmap {

/// Linear value of each 8-bit sRGB code (the exact curve, evaluated once in double).
const std::array<float, 256>& srgb_decode_table_8();
/// Linear value of each 16-bit sRGB code.
const std::vector<float>& srgb_decode_table_16();
/// round(255 * srgb(v)) for linear v, clamped to [0, 255] (NaN and v <= 0 give 0).
std::uint8_t encode_srgb_8(float v);
/// round(255 * v), clamped (alpha and linear channels of 8-bit files).
std::uint8_t encode_linear_8(float v);

}  // namespace envmap
