#include "envmap/core/simd_path.h"

namespace envmap {

bool simd_path_available(SimdPath path) {
  if (path == SimdPath::Baseline) return true;
#if ENVMAP_HAS_AVX2_PATH
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
#else
  return false;
#endif
}

SimdPath best_simd_path() {
  static const SimdPath best = simd_path_available(SimdPath::Avx2) ? SimdPath::Avx2 : SimdPath::Baseline;
  return best;
}

}  // namespace envmap
