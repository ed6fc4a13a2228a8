#include "envmap/material/dfg_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/core/types.h"
#include "envmap/material/microfacet.h"

namespace envmap {
namespace {

constexpr int kGaussPoints = 8;
// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, kGaussPoints> kGaussX = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                                      -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                                      0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, kGaussPoints> kGaussW = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                                      0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                                      0.2223810344533745, 0.1012285362903763};

}  // namespace

double dfg_node(int k, int size) {
  const double x = double(k) / double(size - 1);
  return x * x * x;
}

DfgValue dfg_integral(double n_dot_v, double alpha) {
  const float nv = float(std::min(1.0, std::max(kDfgMinNdotV, n_dot_v)));
  const float a = float(std::min(1.0, std::max(0.0, alpha)));
  const Vec3 v(std::sqrt(std::max(0.0f, 1.0f - nv * nv)), 0.0f, nv);
  const float g1_v = ggx_g1(v, a);
  double scale = 0.0, bias = 0.0;
  for (int k = 0; k < kDfgU1Levels; ++k) {
    const double lo = 1.0 - std::ldexp(1.0, -k);
    const double hi = k + 1 < kDfgU1Levels ? 1.0 - std::ldexp(1.0, -(k + 1)) : 1.0;
    for (int g = 0; g < kGaussPoints; ++g) {
      const double u1 = lo + (hi - lo) * 0.5 * (kGaussX[std::size_t(g)] + 1.0);
      const double w1 = (hi - lo) * 0.5 * kGaussW[std::size_t(g)] / kDfgU2Samples;
      for (int s = 0; s < kDfgU2Samples; ++s) {
        const float u2 = (float(s) + 0.5f) / float(kDfgU2Samples);
        const Vec3 m = sample_visible_normal(v, a, float(u1), u2);
        const float vm = glm::dot(v, m);
        const Vec3 l = 2.0f * vm * m - v;
        if (l.z <= 0.0f || vm <= 0.0f) continue;
        const double weight = w1 * double(ggx_g2(v, l, a) / g1_v);
        const double fc = std::pow(1.0 - double(vm), 5.0);
        scale += weight * (1.0 - fc);
        bias += weight * fc;
      }
    }
  }
  return {scale, bias};
}

std::vector<DfgValue> build_dfg_table(int size, int threads) {
  if (size < 2 || size > 1024) throw InvalidArgument(concat("dfg table size: expected 2..1024, got ", size));
  std::vector<DfgValue> table(std::size_t(size) * std::size_t(size));
  parallel_for(table.size(), 16, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const int i = int(k / std::size_t(size)), j = int(k % std::size_t(size));
      table[k] = dfg_integral(dfg_node(i, size), dfg_node(j, size));
    }
  });
  return table;
}

const std::vector<DfgValue>& dfg_table() {
  static const std::vector<DfgValue> table = build_dfg_table(kDfgTableSize);  // thread-safe init
  return table;
}

DfgValue dfg_lookup(double n_dot_v, double alpha) {
  const std::vector<DfgValue>& t = dfg_table();
  constexpr int n = kDfgTableSize;
  const auto coord = [](double x) {
    const double c = std::cbrt(std::min(1.0, std::max(0.0, std::isnan(x) ? 0.0 : x))) * (n - 1);
    const int i0 = std::min(n - 2, int(c));
    return std::pair<int, double>(i0, c - i0);
  };
  const auto [i, fi] = coord(n_dot_v);
  const auto [j, fj] = coord(alpha);
  const auto at = [&](int a, int b) { return t[std::size_t(a) * n + std::size_t(b)]; };
  const auto lerp2 = [&](double DfgValue::*f) {
    const double r0 = at(i, j).*f * (1 - fj) + at(i, j + 1).*f * fj;
    const double r1 = at(i + 1, j).*f * (1 - fj) + at(i + 1, j + 1).*f * fj;
    return r0 * (1 - fi) + r1 * fi;
  };
  return {lerp2(&DfgValue::scale), lerp2(&DfgValue::bias)};
}

}  // namespace envmap
