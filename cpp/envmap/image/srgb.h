#pragma once
/// The sRGB transfer function (IEC 61966-2-1), exactly: the piecewise curve with its linear toe,
/// not the gamma-2.2 approximation. Values are in [0, 1] on both sides; inputs outside are
/// not clamped here (callers that quantise clamp first).
///
///   decode (sRGB -> linear): c <= 0.04045   ? c / 12.92 : ((c + 0.055) / 1.055)^2.4
///   encode (linear -> sRGB): l <= 0.0031308 ? 12.92 l   : 1.055 l^(1/2.4) - 0.055

#include <cmath>

namespace envmap {

inline double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

inline double linear_to_srgb(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

}  // namespace envmap
