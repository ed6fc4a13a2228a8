#include "envmap/environment/area_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>

#include "envmap/core/types.h"
#include "envmap/environment/mapping.h"

namespace envmap {

const SummedAreaTable& LazySummedAreaTable::get(const float* texels, int width, int height, int channels) const {
  if (const SummedAreaTable* t = m_ready.load(std::memory_order_acquire)) return *t;
  const std::lock_guard<std::mutex> lock(m_mutex);
  if (!m_table) {
    m_table = std::make_unique<const SummedAreaTable>(texels, width, height, channels);
    m_ready.store(m_table.get(), std::memory_order_release);
  }
  return *m_table;
}

bool latlong_area_footprint(float u, float v, float cone_angle, int width, int height, TexelRect& rect) {
  if (!(cone_angle > 0.0f)) return false;
  const double pi = kPiT<double>, h = 0.5 * double(cone_angle), theta = pi * double(v);
  const double w = double(width), hh = double(height);
  const double hy = h / pi * hh;
  const double sin_min = std::min(std::sin(std::max(theta - h, 0.0)), std::sin(std::min(theta + h, pi)));
  const double dphi = sin_min * pi > h ? h / sin_min : pi;
  const double hx = dphi / (2.0 * pi) * w;
  if (hx <= 0.5 && hy <= 0.5) return false;
  const double x = double(u) * w, y = double(v) * hh;
  const double rx = std::max(hx, 0.5), ry = std::max(hy, 0.5);
  rect = dphi >= pi ? TexelRect{0.0, y - ry, w, y + ry} : TexelRect{x - rx, y - ry, x + rx, y + ry};
  return true;
}

bool cube_area_footprint(float s, float t, float cone_angle, int n, TexelRect& rect) {
  if (!(cone_angle > 0.0f)) return false;
  const double sc = 2.0 * double(s) - 1.0, tc = 2.0 * double(t) - 1.0, h = 0.5 * double(cone_angle);
  const double l2 = 1.0 + sc * sc + tc * tc, half_n = 0.5 * double(n);
  const double hx = h * l2 / std::sqrt(1.0 + tc * tc) * half_n, hy = h * l2 / std::sqrt(1.0 + sc * sc) * half_n;
  if (hx <= 0.5 && hy <= 0.5) return false;
  const double x = double(s) * double(n), y = double(t) * double(n);
  const double rx = std::max(hx, 0.5), ry = std::max(hy, 0.5);
  rect = {x - rx, y - ry, x + rx, y + ry};
  return true;
}

namespace {

// Found from the cube-map table itself (mapping.h): step just across the edge and see where
// cube_face_uv lands, so the adjacency cannot disagree with the lookups.
std::array<CubeNeighbour, 24> make_neighbours() {
  std::array<CubeNeighbour, 24> out{};
  const double eps = 1e-3;
  for (int face = 0; face < 6; ++face) {
    for (int edge = 0; edge < 4; ++edge) {
      auto across = [&](double a) {
        const double beyond = edge == 0 || edge == 2 ? -eps : 1.0 + eps;
        const TVec2<double> st = edge < 2 ? TVec2<double>(beyond, a) : TVec2<double>(a, beyond);
        return cube_face_uv(cube_point(face, st));
      };
      const CubeCoord<double> p = across(0.25), q = across(0.75);
      const double d[4] = {p.st.x, 1.0 - p.st.x, p.st.y, 1.0 - p.st.y};
      const int e = int(std::min_element(d, d + 4) - d);
      const double along_p = e < 2 ? p.st.y : p.st.x, along_q = e < 2 ? q.st.y : q.st.x;
      out[std::size_t(face * 4 + edge)] = {p.face, e, along_p > along_q};
    }
  }
  return out;
}

}  // namespace

const CubeNeighbour& cube_neighbour(int face, int edge) {
  static const std::array<CubeNeighbour, 24> table = make_neighbours();
  return table[std::size_t(face * 4 + edge)];
}

void cube_area_average(const std::array<LazySummedAreaTable, 6>& tables, const float* texels, int n, int channels,
                       int face, const TexelRect& rect, float* out) {
  const double nn = double(n);
  const std::size_t face_floats = std::size_t(n) * std::size_t(n) * std::size_t(channels);
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  double area = 0.0;
  auto add = [&](int f, double x0, double y0, double x1, double y1) {
    x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0), x1 = std::min(x1, nn), y1 = std::min(y1, nn);
    if (!(x1 > x0 && y1 > y0)) return;
    tables[std::size_t(f)].get(texels + std::size_t(f) * face_floats, n, n, channels).add_integral(x0, y0, x1, y1, sum);
    area += (x1 - x0) * (y1 - y0);
  };
  add(face, rect.x0, rect.y0, rect.x1, rect.y1);
  // Overhang beyond each edge: depth (texels, at most one face) and span along the edge.
  const double depth[4] = {std::min(-rect.x0, nn), std::min(rect.x1 - nn, nn), std::min(-rect.y0, nn),
                           std::min(rect.y1 - nn, nn)};
  for (int edge = 0; edge < 4; ++edge) {
    const double d = depth[edge];
    if (!(d > 0.0)) continue;
    double a0 = std::max(edge < 2 ? rect.y0 : rect.x0, 0.0), a1 = std::min(edge < 2 ? rect.y1 : rect.x1, nn);
    if (!(a1 > a0)) continue;
    const CubeNeighbour& nb = cube_neighbour(face, edge);
    if (nb.flipped) {
      const double f0 = nn - a1, f1 = nn - a0;
      a0 = f0, a1 = f1;
    }
    switch (nb.edge) {
      case 0:
        add(nb.face, 0.0, a0, d, a1);
        break;
      case 1:
        add(nb.face, nn - d, a0, nn, a1);
        break;
      case 2:
        add(nb.face, a0, 0.0, a1, d);
        break;
      default:
        add(nb.face, a0, nn - d, a1, nn);
        break;
    }
  }
  for (int c = 0; c < channels; ++c) out[c] = float(sum[c] / area);
}

}  // namespace envmap
