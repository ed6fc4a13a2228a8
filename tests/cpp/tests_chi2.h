#pragma once
// Test helpers: quadrature over the sphere and chi-square goodness of fit of direction
// samplers (as Mitsuba's chi2 tests): bins uniform in (theta, phi) about +z, each bin's
// expected count the density integrated over it (a midpoint rule in theta, phi with the
// sin theta Jacobian on a finer grid: it resolves lobes peaked at the poles), bins with
// fewer than 5 expected samples pooled; the statistic turned into a standard normal score by
// the Wilson-Hilferty transform, rejected above kChi2RejectZ (one-sided p < 1e-5).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "envmap/core/types.h"

namespace envmap {

inline constexpr double kChi2RejectZ = 4.3;

inline Vec3 sphere_direction(double theta, double phi) {
  const double s = std::sin(theta);
  return Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(std::cos(theta)));
}

// int f(w) dw over the sphere, midpoint rule on an n_theta x n_phi grid uniform in (theta, phi).
template <typename F>
double integrate_sphere(F&& f, int n_theta, int n_phi) {
  const double dt = kPiT<double> / n_theta, dp = 2.0 * kPiT<double> / n_phi;
  double sum = 0.0;
  for (int a = 0; a < n_theta; ++a) {
    const double t = (a + 0.5) * dt;
    double row = 0.0;
    for (int b = 0; b < n_phi; ++b) row += f(sphere_direction(t, (b + 0.5) * dp));
    sum += row * std::sin(t);
  }
  return sum * dt * dp;
}

struct Chi2Result {
  double chi2 = 0.0;
  int dof = 0;
  double z = 0.0;
};

// `samples` of `n_draws` draws (draws that produced no direction are simply missing) against
// the density `pdf` (per solid angle; it may integrate to less than 1).
template <typename Pdf>
Chi2Result chi2_sphere(const std::vector<Vec3>& samples, int n_draws, Pdf&& pdf, int n_theta = 40, int n_phi = 80,
                       int sub = 8) {
  const double dt = kPiT<double> / n_theta, dp = 2.0 * kPiT<double> / n_phi;
  std::vector<double> observed(std::size_t(n_theta) * n_phi, 0.0), expected(observed.size(), 0.0);
  for (const Vec3& w : samples) {
    const double theta = std::acos(std::clamp(double(w.z), -1.0, 1.0));
    double phi = std::atan2(double(w.y), double(w.x));
    if (phi < 0.0) phi += 2.0 * kPiT<double>;
    const int a = std::min(n_theta - 1, int(theta / dt)), b = std::min(n_phi - 1, int(phi / dp));
    observed[std::size_t(a) * n_phi + b] += 1.0;
  }
  for (int a = 0; a < n_theta; ++a) {
    for (int b = 0; b < n_phi; ++b) {
      double sum = 0.0;
      for (int i = 0; i < sub; ++i) {
        const double theta = (a + (i + 0.5) / sub) * dt;
        for (int j = 0; j < sub; ++j) sum += pdf(sphere_direction(theta, (b + (j + 0.5) / sub) * dp)) * std::sin(theta);
      }
      expected[std::size_t(a) * n_phi + b] = sum * dt * dp / (sub * sub) * n_draws;
    }
  }
  Chi2Result r;
  double pooled_o = 0.0, pooled_e = 0.0;
  for (std::size_t k = 0; k < observed.size(); ++k) {
    if (expected[k] < 5.0) {
      pooled_o += observed[k];
      pooled_e += expected[k];
      continue;
    }
    r.chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
    ++r.dof;
  }
  if (pooled_e >= 5.0) {
    r.chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++r.dof;
  } else if (pooled_o > 20.0) {
    r.chi2 += 1e9;  // samples where the density says there are (almost) none
  }
  r.dof = std::max(1, r.dof - 1);
  const double k = r.dof;
  r.z = (std::cbrt(r.chi2 / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  return r;
}

}  // namespace envmap
