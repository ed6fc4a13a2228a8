#pragma once
/// Image differences, resolution-independent: per-pixel errors and their summary, for image
/// tests (three tiers: a per-pixel threshold, the fraction of pixels allowed over it, a hard limit for any pixel) and the `compare` mode.
///
/// The per-pixel error is the mean over the RGB channels of |a - b| in linear values (images
/// with fewer than 3 channels: over the channels they have; channels beyond the third are
/// ignored). A NaN in either image makes that pixel's error +infinity, so it can never pass
/// a tolerance.

#include <string>

#include "envmap/image/image.h"

namespace envmap {

/// H x W x 1 per-pixel error of two images of equal width, height and channel count
/// (InvalidArgument otherwise, naming both shapes).
Image pixel_error(const Image& a, const Image& b);

/// The three tiers of an image test: at most `fraction` of the pixels may have an error above
/// `threshold`, and no pixel may exceed `hard_limit`.
struct Tolerance {
  double threshold = 0.0;
  double fraction = 0.0;
  double hard_limit = 0.0;
};

/// Summary of a per-pixel error image (one channel; see pixel_error).
struct ErrorStats {
  double mean = 0.0;            ///< mean error over all pixels (+inf if any is infinite)
  double max = 0.0;             ///< largest error
  int max_x = 0, max_y = 0;     ///< where the largest error is (first in row-major order)
  double fraction_above = 0.0;  ///< fraction of pixels whose error exceeds the threshold given
  double threshold = 0.0;       ///< that threshold

  /// True if fraction_above <= tol.fraction and max <= tol.hard_limit (tol.threshold must be
  /// the threshold these statistics were computed with; InvalidArgument otherwise).
  bool passes(const Tolerance& tol) const;
  /// One line with every figure, for failure messages.
  std::string describe() const;
};

/// Statistics of a per-pixel error image against `threshold`. InvalidArgument unless `error`
/// has exactly one channel.
ErrorStats error_stats(const Image& error, double threshold);

/// error_stats(pixel_error(a, b), tol.threshold).
ErrorStats compare_images(const Image& a, const Image& b, const Tolerance& tol);

/// Peak signal-to-noise ratio in dB over the RGB channels (as pixel_error), for values whose
/// range is [0, peak]: 10 log10(peak^2 / MSE); +inf for identical images, -inf if a NaN occurs.
double psnr(const Image& a, const Image& b, double peak = 1.0);

}  // namespace envmap
