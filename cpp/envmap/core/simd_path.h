#pragma once
/// Which instruction set the vectorised structure-of-arrays loops run with, chosen once at run
/// time: the build targets plain x86-64 (SSE2, 4 floats a vector), so a loop that is worth it is
/// compiled twice, for that and for AVX2 (8 floats), and the CPU picks. Both versions run the
/// same IEEE operations lane by lane (no FMA: ENVMAP_TARGET_AVX2 does not enable it, so nothing
/// is contracted), so they give the same bits; tests run both and compare.

namespace envmap {

enum class SimdPath {
  Baseline,  ///< the build's own target (SSE2 on x86-64; everything elsewhere)
  Avx2,      ///< x86-64 with AVX2
};

/// Avx2 where the CPU has it and this build can make it, else Baseline. Cheap after the first call.
SimdPath best_simd_path();

/// True if `path` can run on this CPU (Baseline always).
bool simd_path_available(SimdPath path);

/// Whether a kernel asked to run `path` runs its AVX2 version (asked for and available).
inline bool runs_avx2(SimdPath path) { return path == SimdPath::Avx2 && simd_path_available(SimdPath::Avx2); }

}  // namespace envmap

// The attribute that compiles a function for AVX2 (GCC and Clang on x86-64; empty elsewhere, where
// only Baseline exists). A function given it may only run where simd_path_available(Avx2).
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define ENVMAP_HAS_AVX2_PATH 1
#define ENVMAP_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define ENVMAP_HAS_AVX2_PATH 0
#define ENVMAP_TARGET_AVX2
#endif
