// The split-sum DFG table: at normal view against a 1D float64 quadrature of its definition
// (the half vector bisects n and l, so the integral over l reduces to one over theta_l),
// the mirror limit, determinism over thread counts, lookups at nodes, and bad sizes.
#include "envmap/material/dfg_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {
namespace {

// scale and bias at n.v = 1: D(h) G2 / 4 over l, h at theta_l / 2, Lambda(v) = 0, v.h = cos(theta_l / 2).
DfgValue normal_view(double alpha) {
  const int n = 200000;
  const double a2 = alpha * alpha, pi = 3.14159265358979323846;
  DfgValue sum;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * (pi / 2) / n;
    const double ch2 = 0.5 * (1.0 + std::cos(t)), vh = std::sqrt(ch2);
    const double d = a2 / (pi * std::pow(ch2 * (a2 - 1.0) + 1.0, 2.0));
    const double g2 = 1.0 / (1.0 + 0.5 * (std::sqrt(1.0 + a2 * std::pow(std::tan(t), 2.0)) - 1.0));
    const double f = d * g2 / 4.0 * std::sin(t) * (pi / 2) / n * 2.0 * pi;
    const double fc = std::pow(1.0 - vh, 5.0);
    sum.scale += f * (1.0 - fc);
    sum.bias += f * fc;
  }
  return sum;
}

TEST(DfgTable, NormalViewMatchesTheOneDimensionalIntegral) {
  for (const double alpha : {0.05, 0.2, 0.5, 0.8, 1.0}) {
    const DfgValue want = normal_view(alpha), got = dfg_integral(1.0, alpha);
    EXPECT_NEAR(got.scale, want.scale, 1e-3) << alpha;
    EXPECT_NEAR(got.bias, want.bias, 1e-5) << alpha;
  }
}

TEST(DfgTable, AlphaZeroIsTheSchlickMirror) {
  for (const double nv : {1e-3, 0.1, 0.5, 0.9, 1.0}) {
    const double fc = std::pow(1.0 - nv, 5.0);
    const DfgValue got = dfg_integral(nv, 0.0);
    EXPECT_NEAR(got.scale, 1.0 - fc, 1e-6) << nv;
    EXPECT_NEAR(got.bias, fc, 1e-6) << nv;
  }
}

TEST(DfgTable, BitIdenticalForAnyThreadCountAndLookupsHitNodes) {
  const std::vector<DfgValue> one = build_dfg_table(12, 1), two = build_dfg_table(12, 2);
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].scale, two[k].scale);
    EXPECT_EQ(one[k].bias, two[k].bias);
  }
  const std::vector<DfgValue>& table = dfg_table();
  ASSERT_EQ(table.size(), std::size_t(kDfgTableSize) * kDfgTableSize);
  for (const int i : {0, 5, 40, kDfgTableSize - 1}) {
    for (const int j : {0, 17, kDfgTableSize - 1}) {
      const DfgValue node = table[std::size_t(i) * kDfgTableSize + std::size_t(j)];
      const DfgValue got = dfg_lookup(dfg_node(i, kDfgTableSize), dfg_node(j, kDfgTableSize));
      EXPECT_NEAR(got.scale, node.scale, 1e-9);
      EXPECT_NEAR(got.bias, node.bias, 1e-9);
    }
  }
}

TEST(DfgTable, BadSizesThrow) {
  EXPECT_THROW(build_dfg_table(1), InvalidArgument);
  EXPECT_THROW(build_dfg_table(5000), InvalidArgument);
}

}  // namespace
}  // namespace envmap
