#pragma once
/// Direction -> lat-long (u, v) for the samplers: mapping.h's latlong_uv with a polynomial
/// atan2, one direction at a time and in batches (structure of arrays) that the compiler
/// vectorises. Both give the same bits: the batch runs the same IEEE operations in the same
/// order, lane by lane, with selects in place of branches.
///
/// ERROR (measured; tests/cpp/environment/batch_lookup_test.cpp and sampling_test.cpp against
/// libm's double atan2, tests/python/test_fast_latlong.py against numpy float64):
///   fast_atan2: |error| < 4e-8 rad (the minimax polynomial's own error; the float result adds
///   half an ulp, 1.2e-7 rad near pi). u and v: |error| < 1.5e-7, float32's own rounding near 1
///   dominating. In texels: at most 1.4e-3 texel along u of a 16384-wide map and 1.0e-3 along v
///   of an 8192-tall one, far below a texel.

#include <cmath>
#include <cstddef>

#include "envmap/core/simd_path.h"
#include "envmap/core/types.h"

namespace envmap {

/// atan2(y, x) by a minimax polynomial of the octant ratio: |error| < 4e-8 rad (below the
/// float resolution of the lat-long u near 1) and signed zeros as std::atan2, for finite
/// inputs (NaN in, NaN or any value out). Branch-free, so the batch loops vectorise.
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;
  const float hi = steep ? ay : ax, lo = steep ? ax : ay;
  // hi = 0 only for x = y = 0: then lo = 0 and a = 0, and the selects below give std::atan2's
  // +-0 / +-pi.
  const float a = lo / (hi > 0.0f ? hi : 1.0f), s = a * a;
  float r = -4.055116852e-03f;
  r = r * s + 2.186489062e-02f;
  r = r * s - 5.591502655e-02f;
  r = r * s + 9.642387759e-02f;
  r = r * s - 1.390870072e-01f;
  r = r * s + 1.994657912e-01f;
  r = r * s - 3.332986189e-01f;
  r = (r * s + 9.999993358e-01f) * a;
  r = steep ? 1.57079632679f - r : r;
  r = std::copysign(1.0f, x) < 0.0f ? 3.14159265359f - r : r;  // signbit(x), as a select
  return std::copysign(r, y);                                   // r >= 0: signbit(y) ? -r : r
}

/// mapping.h's latlong_uv with fast_atan2 (what the samplers use); d need not be unit.
inline Vec2 latlong_uv_fast(const Vec3& d) {
  const float phi = fast_atan2(-d.x, d.z), theta = fast_atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
  float u = 0.5f + phi * (0.5f / 3.14159265359f);
  u = u >= 1.0f ? u - 1.0f : u;
  return {u, theta * (1.0f / 3.14159265359f)};
}

/// latlong_uv_fast of directions (x[k], y[k], z[k]), k < count, into u[k], v[k]: the same bits,
/// vectorised (`path` as core/simd_path.h; every path gives the same bits). No output may alias
/// an input.
void latlong_uv_batch(const float* x, const float* y, const float* z, std::size_t count, float* u, float* v,
                      SimdPath path = best_simd_path());

}  // namespace envmap
