#pragma once
/// Exposure and tone curves: how linear radiance becomes display values in [0, 1] when an image
/// is written to an 8-bit file (PNG, JPEG, BMP; image_io.h then sRGB-encodes them). Linear files
/// (EXR, HDR, TIFF) are never tone mapped.
///
/// Exposure is in stops (EV): every colour channel is multiplied by 2^exposure first. Then, per
/// channel c >= 0 (negative values are taken as 0, NaN as 0):
///   clip      min(c, 1)
///   reinhard  c / (1 + c)                                  (Reinhard et al. 2002, the simple operator)
///   aces      c (2.51 c + 0.03) / (c (2.43 c + 0.59) + 0.14), clamped to [0, 1]
///             (Narkowicz 2015's fit of the ACES reference rendering transform; no 0.6 pre-scale)
///   hable     h(2 c) / h(11.2), h(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F with
///             A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30 (Hable 2010, the
///             Uncharted 2 filmic curve, exposure bias 2, white point 11.2), clamped to [0, 1]
/// Alpha (the 2nd channel of a 2-channel image, the 4th of a 4-channel one) is left untouched.
///
/// Automatic exposure puts the 99th percentile of the image's luminance
/// (Y = 0.2126 R + 0.7152 G + 0.0722 B, over pixels with finite Y) at 1 before the curve, so with
/// `clip` about 1% of the pixels saturate; an image whose percentile is 0 gets exposure 0.

#include <array>
#include <cstddef>
#include <string>

#include "envmap/core/name_table.h"
#include "envmap/image/image.h"

namespace envmap {

enum class ToneCurve { Clip, Reinhard, Aces, Hable };
inline constexpr NameTable<ToneCurve, 4> kToneCurveNames{
    "tone curve",
    {{{"clip", ToneCurve::Clip}, {"reinhard", ToneCurve::Reinhard}, {"aces", ToneCurve::Aces}, {"hable", ToneCurve::Hable}}}};

/// The luminance percentile automatic exposure targets, and the value it is put at.
constexpr float kAutoExposurePercentile = 99.0f;
constexpr float kAutoExposureTarget = 1.0f;

struct ToneMap {
  float exposure = 0.0f;  ///< stops; finite
  ToneCurve curve = ToneCurve::Clip;
  /// True: `exposure` is replaced by auto_exposure() of the image being written.
  bool auto_exposure = false;
};

/// The curve at one exposed, non-negative channel value (see above).
float tone_curve(ToneCurve curve, float c);

/// The exposure (stops) that puts the image's 99th-percentile luminance at 1; 0 if it is 0 or
/// the image has no finite luminance. Images with fewer than 3 channels use channel 0 as Y.
float auto_exposure(const Image& image);

/// The display-referred image: exposure, then the curve, per colour channel (see above).
/// Throws InvalidArgument for a non-finite exposure.
Image tone_mapped(const Image& image, const ToneMap& tonemap);

/// The tone map the command lines' --exposure EV|auto and --tonemap CURVE name: `exposure` is a
/// finite number of stops or "auto", `curve` a name of kToneCurveNames. Throws InvalidArgument
/// naming the flag and what was expected.
ToneMap parse_tone_map(const std::string& exposure, const std::string& curve);

/// True unless `tonemap` is the default (exposure 0, clip): whether a flag asked for anything.
bool is_default(const ToneMap& tonemap);

}  // namespace envmap
