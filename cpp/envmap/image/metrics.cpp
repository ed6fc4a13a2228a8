#include "envmap/image/metrics.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include "envmap/core/error.h"

namespace envmap {
namespace {

void check_same_shape(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels()) {
    throw InvalidArgument(concat("images differ in shape: ", a.height(), "x", a.width(), "x", a.channels(),
                                 " vs ", b.height(), "x", b.width(), "x", b.channels(), " (H x W x C)"));
  }
  if (a.empty()) throw InvalidArgument("cannot compare empty images");
}

int colour_channels(const Image& image) { return image.channels() < 3 ? image.channels() : 3; }

}  // namespace

Image pixel_error(const Image& a, const Image& b) {
  check_same_shape(a, b);
  const int n = colour_channels(a);
  Image error(a.width(), a.height(), 1);
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const float* pa = a.pixel(x, y);
      const float* pb = b.pixel(x, y);
      double sum = 0.0;
      for (int c = 0; c < n; ++c) sum += std::abs(double(pa[c]) - double(pb[c]));
      // NaN compares false against every threshold; infinity fails them all, as it should.
      error.at(x, y, 0) = std::isnan(sum) ? std::numeric_limits<float>::infinity() : float(sum / n);
    }
  }
  return error;
}

ErrorStats error_stats(const Image& error, double threshold) {
  if (error.channels() != 1 || error.empty()) {
    throw InvalidArgument(
        concat("error_stats: expected a one-channel error image, got ", error.channels(), " channels"));
  }
  ErrorStats s;
  s.threshold = threshold;
  s.max = -1.0;
  double sum = 0.0;
  std::size_t above = 0;
  for (int y = 0; y < error.height(); ++y) {
    for (int x = 0; x < error.width(); ++x) {
      const double e = error.at(x, y, 0);
      sum += e;
      if (!(e <= threshold)) ++above;
      if (!(e <= s.max)) {
        s.max = e;
        s.max_x = x;
        s.max_y = y;
      }
    }
  }
  s.mean = sum / double(error.pixel_count());
  s.fraction_above = double(above) / double(error.pixel_count());
  return s;
}

bool ErrorStats::passes(const Tolerance& tol) const {
  if (tol.threshold != threshold) {
    throw InvalidArgument(concat("ErrorStats::passes: statistics were computed for threshold ", threshold,
                                 ", tolerance has ", tol.threshold));
  }
  return fraction_above <= tol.fraction && max <= tol.hard_limit;
}

std::string ErrorStats::describe() const {
  return concat("mean error ", mean, ", max ", max, " at (x ", max_x, ", y ", max_y, "), ",
                fraction_above * 100.0, "% of pixels above ", threshold);
}

ErrorStats compare_images(const Image& a, const Image& b, const Tolerance& tol) {
  return error_stats(pixel_error(a, b), tol.threshold);
}

double psnr(const Image& a, const Image& b, double peak) {
  check_same_shape(a, b);
  if (!(peak > 0.0)) throw InvalidArgument(concat("psnr: peak must be > 0, got ", peak));
  const int n = colour_channels(a);
  double sum = 0.0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const float* pa = a.data() + p * std::size_t(a.channels());
    const float* pb = b.data() + p * std::size_t(b.channels());
    for (int c = 0; c < n; ++c) sum += (double(pa[c]) - pb[c]) * (double(pa[c]) - pb[c]);
  }
  const double mse = sum / (double(a.pixel_count()) * n);
  if (std::isnan(mse)) return -std::numeric_limits<double>::infinity();
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

}  // namespace envmap
