#include "envmap/environment/fast_latlong.h"

#include <cmath>
#include <cstddef>

#include "envmap/core/simd_path.h"

namespace envmap {
namespace {

// One loop of inlined selects and arithmetic: GCC and Clang vectorise it (-fopt-info-vec), 4 wide
// for the baseline and 8 wide for AVX2.
__attribute__((always_inline)) inline void uv_loop(const float* __restrict x, const float* __restrict y,
                                                   const float* __restrict z, std::size_t count,
                                                   float* __restrict u, float* __restrict v) {
  for (std::size_t k = 0; k < count; ++k) {
    const Vec2 uv = latlong_uv_fast(Vec3(x[k], y[k], z[k]));
    u[k] = uv.x;
    v[k] = uv.y;
  }
}

void uv_baseline(const float* x, const float* y, const float* z, std::size_t count, float* u, float* v) {
  uv_loop(x, y, z, count, u, v);
}

ENVMAP_TARGET_AVX2 void uv_avx2(const float* x, const float* y, const float* z, std::size_t count, float* u,
                                float* v) {
  uv_loop(x, y, z, count, u, v);
}

}  // namespace

void latlong_uv_batch(const float* x, const float* y, const float* z, std::size_t count, float* u, float* v,
                      SimdPath path) {
  if (runs_avx2(path)) {
    uv_avx2(x, y, z, count, u, v);
  } else {
    uv_baseline(x, y, z, count, u, v);
  }
}

}  // namespace envmap
