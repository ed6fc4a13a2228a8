#pragma once
/// Summed-area tables (Crow 1984): box averages of an image over any axis-aligned rectangle in
/// a constant number of reads, whatever its size. The environment maps' "area" filter (Greene
/// 1986; area_filter.h) reads them.
///
/// TABLE: for a W x H image f (texel (i, j) covers [i, i + 1) x [j, j + 1)) the table holds the
/// (W + 1) x (H + 1) corner sums S(i, j) = sum of f over texels (a, b) with a < i, b < j, in
/// DOUBLE precision, per channel. A float table fails on large maps: S grows to ~W H max(f)
/// (8 10^6 texels of a 4096 x 2048 map, times 10^4 for a sun) where a float's spacing is ~1,
/// so the difference of four such sums loses every digit of a small dim rectangle; a double's
/// 53 bits leave ~1e-9 of it (summed_area_test.cpp measures both). Memory: 8 C (W + 1)(H + 1)
/// bytes, 200 MB for a 4096 x 2048 RGB map; the constructor checks core/memory_budget.h first.
///
/// CONTINUOUS RECTANGLES: I(x, y) = integral of f over [0, x] x [0, y] is bilinear inside each
/// texel cell, so interpolating S bilinearly gives it exactly; the integral over
/// [x0, x1] x [y0, y1] is I(x1, y1) - I(x0, y1) - I(x1, y0) + I(x0, y0) (4 reads at integer
/// corners, 16 otherwise), partial texels weighted by their overlap. A 1 x 1 rectangle centred
/// at (x, y) averages exactly what a bilinear read at (x, y) interpolates.

#include <cstddef>
#include <vector>

namespace envmap {

class SummedAreaTable {
 public:
  /// The table of the width x height image of `channels` (1..4) interleaved floats at
  /// `texels` (rows top-down). Throws InvalidArgument if over the memory budget.
  SummedAreaTable(const float* texels, int width, int height, int channels);

  int width() const { return m_width; }
  int height() const { return m_height; }
  int channels() const { return m_channels; }
  /// Corner sum S(i, j) of channel c, i in [0, W], j in [0, H].
  double corner(int i, int j, int c) const {
    return m_sums[(std::size_t(j) * std::size_t(m_width + 1) + std::size_t(i)) * std::size_t(m_channels) +
                  std::size_t(c)];
  }
  /// Adds the integral of every channel over [x0, x1] x [y0, y1] (clamped to the image;
  /// empty if x1 <= x0 or y1 <= y0) to out[0..channels).
  void add_integral(double x0, double y0, double x1, double y1, double* out) const;

 private:
  /// I(x, y) of every channel (x in [0, W], y in [0, H]), scaled by `sign`, added to out.
  void add_corner_integral(double x, double y, double sign, double* out) const;

  int m_width, m_height, m_channels;
  std::vector<double> m_sums;
};

/// Average over the rectangle [x0, x1] x [y0, y1] of the image, x wrapping with period
/// width (a rectangle crossing x = 0 or x = W is split in two; one as wide as the image or wider
/// is every column), y clamped to [0, H] (the average is over the part inside). Writes
/// channels() floats; the rectangle must have positive area inside the image.
void box_average_wrap_x(const SummedAreaTable& table, double x0, double y0, double x1, double y1, float* out);

}  // namespace envmap
