#pragma once
// Closed forms the optics tests check the library against, written from the textbook once.
#include <cmath>

namespace envmap::reference {

// Unpolarised Fresnel reflectance in the sine/tangent form (Hecht, Optics, eq. 4.42-4.43), from
// the angles themselves (not the cosine form the library uses).
inline double textbook_fresnel(double theta_i, double n1, double n2) {
  const double s = n1 / n2 * std::sin(theta_i);
  if (s > 1) return 1.0;
  if (theta_i == 0) return std::pow((n1 - n2) / (n1 + n2), 2);
  const double theta_t = std::asin(s);
  const double rs = std::sin(theta_i - theta_t) / std::sin(theta_i + theta_t);
  const double rp = std::tan(theta_i - theta_t) / std::tan(theta_i + theta_t);
  return 0.5 * (rs * rs + rp * rp);
}

}  // namespace envmap::reference
