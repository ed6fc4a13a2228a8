#pragma once
/// Conversions between layouts. Each output texel is the source read over the output texel's
/// footprint, so downsizing does not alias and upsizing is plain (bi/tri)linear:
///   - output texel (i, j) spans angles (ex, ey) along its row and its column: lat-long
///     ((2 pi / W) sin theta, pi / H); cube (a, a) with a = (2/N) / (1 + sc^2 + tc^2)^(3/4)
///     (the square root of its solid angle); sphere map (4/S, 4/S) (likewise; equal-area);
///   - it is split into kx x ky sub-texels, k = supersampling_for(e / A) per axis, A the
///     source's coarsest texel angle (texel_angle(): lat-long 2 pi / W, cube 2/N, sphere 4/S):
///     1 up to a ratio of 2, then ceil(ratio / 2), at most 8 — sub-texels no wider than about
///     two source texels;
///   - each sub-texel centre's direction is read with trilinear filtering at the cone angle
///     sqrt(ex ey / (kx ky)) (the sub-texel's size), i.e. at lod = log2(cone / a), a the
///     source's texel angle at that direction (mapping.h), and the reads are averaged.
/// Same-size lat-long -> lat-long therefore reads every texel centre at lod 0 (a copy), and a
/// 4096-wide map becomes 64^2 faces by averaging 8 x 8 reads at lod ~1.3 per texel.
/// Sphere-map texels outside the unit disk hold the rim direction (-z in eye space), so that
/// filtering at the rim reads sensible values.
/// Work is split over output rows by parallel_for (deterministic for any thread count), a
/// task taking the same row of every cube face. Every read, a sub-texel's included, goes through
/// the map's batched lookup (EnvironmentMap::sample_batch, the same bits as one read at a time).
/// Each output row is checked for NaN and infinity as it is finished, while it is in cache
/// (filtering finite values can overflow); the output map then skips its constructor's own pass
/// over the values, unless the check found one (the constructor then names it).
/// `progress` (may be null) is started with the number of output rows, advanced as rows finish,
/// and checked for cancellation between chunks (throwing Cancelled).

#include <memory>

#include "envmap/core/progress.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/flat_map.h"

namespace envmap {

/// Largest output side accepted (lat-long width, cube face, sphere map); larger throws.
constexpr int kMaxConvertSize = 32768;

/// A width x width/2 lat-long map; width even, 2..kMaxConvertSize.
std::shared_ptr<LatLongMap> to_latlong(const EnvironmentMap& source, int width, Progress* progress = nullptr,
                                       int threads = 0);
/// A cube map of size x size faces; size 1..kMaxConvertSize.
std::shared_ptr<CubeMap> to_cube(const EnvironmentMap& source, int size, Progress* progress = nullptr,
                                 int threads = 0);
/// A size x size sphere map for the view `eye_from_world` (a rotation); size 1..kMaxConvertSize.
std::shared_ptr<SphereMap> to_sphere(const EnvironmentMap& source, int size,
                                     const Mat3& eye_from_world = Mat3(1.0f), Progress* progress = nullptr,
                                     int threads = 0);

/// A flat map of `projection` (flat_map.h) `size` texels high (the dual fisheye 2 size wide);
/// size 1..kMaxConvertSize. Texels outside a disk hold the rim's direction (angular) or the
/// lens direction extrapolated beyond the image circle (fisheye), so filtering at the rim reads
/// sensible values.
std::shared_ptr<FlatMap> to_flat(const EnvironmentMap& source, int size, const FlatProjection& projection,
                                 Progress* progress = nullptr, int threads = 0);

/// Sub-samples per axis for an output texel `ratio` times wider than the source's coarsest texel.
int supersampling_for(float ratio);

}  // namespace envmap
