#include "envmap/environment/summed_area.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/memory_budget.h"

namespace envmap {

SummedAreaTable::SummedAreaTable(const float* texels, int width, int height, int channels)
    : m_width(width), m_height(height), m_channels(channels) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4)
    throw InvalidArgument(concat("summed-area table: expected a W x H >= 1 x 1 image with 1 to 4 channels, got ",
                                 width, "x", height, "x", channels));
  const std::size_t w1 = std::size_t(width) + 1, h1 = std::size_t(height) + 1, c = std::size_t(channels);
  check_allocation(double(w1) * double(h1) * double(c) * sizeof(double),
                   concat("the summed-area table of a ", width, "x", height, "x", channels,
                          " map (doubles, for filter \"area\")"));
  m_sums.assign(w1 * h1 * c, 0.0);
  // Row by row: S(i + 1, j + 1) = S(i + 1, j) + (sum of row j's first i + 1 texels). Serial, so
  // the table is the same bits on any machine and thread count.
  std::vector<double> row(c);
  for (std::size_t j = 0; j < std::size_t(height); ++j) {
    std::fill(row.begin(), row.end(), 0.0);
    const float* src = texels + j * std::size_t(width) * c;
    const double* above = m_sums.data() + j * w1 * c;
    double* here = m_sums.data() + (j + 1) * w1 * c;
    for (std::size_t i = 0; i < std::size_t(width); ++i)
      for (std::size_t k = 0; k < c; ++k) {
        row[k] += double(src[i * c + k]);
        here[(i + 1) * c + k] = above[(i + 1) * c + k] + row[k];
      }
  }
}

void SummedAreaTable::add_corner_integral(double x, double y, double sign, double* out) const {
  x = std::clamp(x, 0.0, double(m_width));
  y = std::clamp(y, 0.0, double(m_height));
  const int i = std::min(int(x), m_width - 1), j = std::min(int(y), m_height - 1);
  const double fx = x - double(i), fy = y - double(j);
  const double w00 = (1.0 - fx) * (1.0 - fy), w10 = fx * (1.0 - fy), w01 = (1.0 - fx) * fy, w11 = fx * fy;
  for (int c = 0; c < m_channels; ++c) {
    out[c] += sign * (w00 * corner(i, j, c) + w10 * corner(i + 1, j, c) + w01 * corner(i, j + 1, c) +
                      w11 * corner(i + 1, j + 1, c));
  }
}

void SummedAreaTable::add_integral(double x0, double y0, double x1, double y1, double* out) const {
  x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0);
  x1 = std::min(x1, double(m_width)), y1 = std::min(y1, double(m_height));
  if (!(x1 > x0 && y1 > y0)) return;
  add_corner_integral(x1, y1, 1.0, out);
  add_corner_integral(x0, y1, -1.0, out);
  add_corner_integral(x1, y0, -1.0, out);
  add_corner_integral(x0, y0, 1.0, out);
}

void box_average_wrap_x(const SummedAreaTable& table, double x0, double y0, double x1, double y1, float* out) {
  const double w = double(table.width()), h = double(table.height());
  y0 = std::max(y0, 0.0), y1 = std::min(y1, h);
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  double width = x1 - x0;
  if (width >= w) {  // every column
    table.add_integral(0.0, y0, w, y1, sum);
    width = w;
  } else {
    const double shift = std::floor(x0 / w) * w;  // x0 into [0, W); x1 then < 2 W
    x0 -= shift, x1 -= shift;
    table.add_integral(x0, y0, std::min(x1, w), y1, sum);
    if (x1 > w) table.add_integral(0.0, y0, x1 - w, y1, sum);
  }
  const double area = width * (y1 - y0);
  for (int c = 0; c < table.channels(); ++c) out[c] = float(sum[c] / area);
}

}  // namespace envmap
