#pragma once
/// Bilinear and trilinear reads of a lat-long mip pyramid (u wraps, v clamps) for a batch of
/// lookups, vectorised: every lookup's texel addressing (scale, floor, wrap, clamp, weights) runs
/// in structure-of-arrays loops, for AVX2 where the CPU has it (core/simd_path.h); then the
/// texels are gathered, a few lookups ahead of their blend being asked of the caches, and
/// blended. The arithmetic is bilinear_taps<C, true> and blend_taps<C> of sampling.h and
/// trilinear()'s blend, operation for operation, so each read is bit for bit the one-lookup
/// read (tests/cpp/environment/batch_lookup_test.cpp).

#include <cstddef>

#include "envmap/core/simd_path.h"
#include "envmap/environment/sampling.h"

namespace envmap {

/// A batch of reads: read k takes level[k] at texture coordinates (u[k], v[k]) and, if
/// blend[k] > 0, also level[k] + 1, blended as trilinear() blends: a + blend (b - a).
/// level[k] < 0 reads zeros (an invalid direction).
struct LatLongReads {
  const float* u;
  const float* v;
  const int* level;
  const float* blend;
};

/// The reads of lookups in directions (x[k], y[k], z[k]) at mip levels lod[k] (nullptr: all 0) of
/// a pyramid of `levels` levels, k < count, as sampling.h reads them: Bilinear reads level_of(lod),
/// Trilinear (`trilinear`) the levels trilinear() blends (level[k] = floor of the clamped lod,
/// blend[k] its fraction, 0 at the last level); a direction that is not valid_direction() reads
/// nothing (level[k] = -1). Vectorised as read_latlong_batch.
void plan_latlong_reads(const float* x, const float* y, const float* z, const float* lod, std::size_t count,
                        int levels, bool trilinear, int* level, float* blend, SimdPath path = best_simd_path());

/// The reads of `reads`, k < count, of the pyramid `levels` (level_count levels), C = channels
/// floats each into out[k * C ...]. Levels hold fewer than 2^32 texels (LatLongMap's limit).
void read_latlong_batch(const FlatLevel* levels, int level_count, int channels, const LatLongReads& reads,
                        std::size_t count, float* out, SimdPath path = best_simd_path());

}  // namespace envmap
