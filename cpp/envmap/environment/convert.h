#pragma once
/// Conversions between layouts. Each output texel is the source read over the output texel's
/// footprint, so downsizing does not alias and upsizing is plain (bi/tri)linear:
///   - the output texel's angular size f (radians) is that of its layout: lat-long pi/H (its
///     height, the larger of its two sides), cube (2/N)/(1 + sc^2 + tc^2)^(3/4) (the square
///     root of its solid angle), sphere map 4/S (likewise; the map is equal-area);
///   - with a the source's texel angle at the output texel's centre direction (mapping.h) and
///     ratio = f / a, the texel is split into k x k sub-texels, k = 1 for ratio <= 2, else
///     min(8, ceil(ratio / 2)); each sub-texel centre's direction is read with trilinear
///     filtering at cone angle f / k (so at lod = log2(ratio / k), about 1 when k > 1), and
///     the k^2 reads are averaged. Sub-texels keep mip texels near two source texels wide,
///     which also covers the lat-long poles, where the texel-space mips are too narrow.
/// Sphere-map texels outside the unit disk hold the rim direction (-z in eye space), so that
/// filtering at the rim reads sensible values.
/// Work is split over output rows by parallel_for (deterministic for any thread count);
/// `progress` (may be null) is started with the number of output rows, advanced as rows
/// finish, and checked for cancellation between chunks (throwing Cancelled).

#include <memory>

#include "envmap/core/progress.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/sphere_map.h"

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
std::shared_ptr<SphereMap> to_sphere(const EnvironmentMap& source, int size, const Mat3& eye_from_world = Mat3(1.0f),
                                     Progress* progress = nullptr, int threads = 0);

/// Sub-samples per axis for an output texel `ratio` times wider than the source's (see above).
int supersampling_for(float ratio);

}  // namespace envmap
