#include "envmap/environment/fast_latlong.h"

#include <cmath>
#include <cstddef>

namespace envmap {

void latlong_uv_batch(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                      std::size_t count, float* __restrict u, float* __restrict v) {
  // One loop of inlined selects and arithmetic: GCC and Clang vectorise it (-fopt-info-vec).
  for (std::size_t k = 0; k < count; ++k) {
    const Vec2 uv = latlong_uv_fast(Vec3(x[k], y[k], z[k]));
    u[k] = uv.x;
    v[k] = uv.y;
  }
}

}  // namespace envmap
