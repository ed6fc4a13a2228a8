#pragma once
/// Probe capture: the cube map a reflection probe at a point holds (docs/architecture.md).
///
/// Texel (i, j) of face f (mapping.h: +X, -X, +Y, -Y, +Z, -Z, row 0 at t = 0) holds the mean,
/// over options.spp samples at (s, t) = ((i, j) + Camera::sample_offset(k, spp)) / size (spp = 1:
/// the texel centre), of the raytrace mode's radiance (raytrace_renderer.h, options.max_depth,
/// options.filter for the map lookups) along cube_dir(f, (s, t)) from `at`. The primary ray
/// cone's spread is the texel's angular size (2/size)/(1 + sc^2 + tc^2)^(3/4), the same as
/// convert.h's to_cube, so a capture of an empty scene with the trilinear filter equals
/// to_cube(environment, size) where that reads one sub-texel (source texels at most twice as
/// small as the capture's).
/// With `exclude_objects` (the usual probe) role=object geometry is invisible: the probe sees
/// the room, not the objects it will light. options.mode, aovs and probe are ignored.
/// Work is split over face rows by parallel_for (deterministic for any options.threads);
/// `progress` (may be null) is started with 6 * size * size texels and advanced per row;
/// cancellation is checked between rows (throws Cancelled).

#include <memory>

#include "envmap/core/progress.h"
#include "envmap/environment/cube_map.h"
#include "envmap/render/options.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// Largest capture face size.
constexpr int kMaxCaptureSize = 8192;

/// Throws InvalidArgument naming the argument unless `at` is finite, size in [1, kMaxCaptureSize]
/// and the options valid (validate(options)). The result has 3 channels, linear RGB.
std::shared_ptr<CubeMap> capture(const Scene& scene, const Vec3& at, int size, bool exclude_objects = true,
                                 const RenderOptions& options = {}, Progress* progress = nullptr);

}  // namespace envmap
