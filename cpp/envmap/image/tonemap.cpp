#include "envmap/image/tonemap.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {
namespace {

double hable_partial(double x) {
  constexpr double A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30;
  return (x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F) - E / F;
}

bool is_alpha(int channel, int channels) {
  return (channels == 2 && channel == 1) || (channels == 4 && channel == 3);
}

}  // namespace

float tone_curve(ToneCurve curve, float c) {
  if (!(c > 0.0f)) return 0.0f;  // negatives and NaN
  switch (curve) {
    case ToneCurve::Clip:
      return std::min(c, 1.0f);
    case ToneCurve::Reinhard:
      // +inf / (1 + inf) is NaN; the limit is 1.
      return std::isinf(c) ? 1.0f : c / (1.0f + c);
    case ToneCurve::Aces: {
      if (std::isinf(c)) return 1.0f;
      const double x = c;
      return float(std::clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0));
    }
    case ToneCurve::Hable: {
      if (std::isinf(c)) return 1.0f;
      static const double white = hable_partial(11.2);
      return float(std::clamp(hable_partial(2.0 * double(c)) / white, 0.0, 1.0));
    }
  }
  return 0.0f;
}

float auto_exposure(const Image& image) {
  std::vector<float> luminance;
  luminance.reserve(image.pixel_count());
  const int channels = image.channels();
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const float* p = image.pixel(x, y);
      const float lum = channels >= 3 ? 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2] : p[0];
      if (std::isfinite(lum)) luminance.push_back(std::max(lum, 0.0f));
    }
  }
  if (luminance.empty()) return 0.0f;
  // Nearest-rank percentile: deterministic and exact for any pixel order.
  const std::size_t rank = std::min(
      luminance.size() - 1, std::size_t(std::ceil(double(kAutoExposurePercentile) / 100.0 * double(luminance.size()))) - 1);
  std::nth_element(luminance.begin(), luminance.begin() + std::ptrdiff_t(rank), luminance.end());
  const float p = luminance[rank];
  return p > 0.0f ? float(std::log2(double(kAutoExposureTarget) / double(p))) : 0.0f;
}

Image tone_mapped(const Image& image, const ToneMap& tonemap) {
  const float exposure = tonemap.auto_exposure ? auto_exposure(image) : tonemap.exposure;
  if (!std::isfinite(exposure)) {
    throw InvalidArgument(concat("exposure: expected a finite number of stops, got ", exposure));
  }
  const float scale = float(std::exp2(double(exposure)));
  Image out = image;
  const int channels = image.channels();
  float* v = out.data();
  for (std::size_t k = 0; k < out.size(); ++k) {
    const int c = int(k % std::size_t(channels));
    if (!is_alpha(c, channels)) v[k] = tone_curve(tonemap.curve, v[k] * scale);
  }
  return out;
}

ToneMap parse_tone_map(const std::string& exposure, const std::string& curve) {
  ToneMap tonemap;
  try {
    tonemap.curve = kToneCurveNames.parse(curve);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(concat("--tonemap: ", e.what()));
  }
  if (exposure == "auto") {
    tonemap.auto_exposure = true;
    return tonemap;
  }
  const char* begin = exposure.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (exposure.empty() || end != begin + exposure.size() || !std::isfinite(value)) {
    throw InvalidArgument(
        concat("--exposure \"", exposure, "\": expected a finite number of stops (EV) or \"auto\""));
  }
  tonemap.exposure = float(value);
  return tonemap;
}

bool is_default(const ToneMap& tonemap) {
  return !tonemap.auto_exposure && tonemap.exposure == 0.0f && tonemap.curve == ToneCurve::Clip;
}

}  // namespace envmap
