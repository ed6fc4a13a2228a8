#pragma once
/// Fitting a box parallax proxy to a scene (docs/compare.md, "Fitting a proxy"): from the
/// probe's point, which axis-aligned box do the visible environment surfaces bound, and how
/// much of the view from there does no surface cover — the openings where a box proxy invents
/// walls (the PROXY label of compare/proxy_check.h).
///
/// Rays leave `at` through the centres of the texels of a size x size cube (mapping.h's
/// cube_dir, as capture.h) and are intersected with role=environment geometry only
/// (role=object geometry is passed through: the proxy is of the room, not the objects in it).
///   box: the min and max, per axis, of the hit points. Every hit point lies on a surface, so
///     the box lies within the surfaces' true bound and approaches it as size grows (a face
///     can fall short by about a texel's footprint: the distance times 2 / size).
///   open_fraction: the exact solid angles of the texels whose ray hits nothing, over 4 pi.
/// Deterministic for any thread count (per-texel results, summed in texel order).

#include "envmap/core/types.h"
#include "envmap/environment/probe.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// Largest fit_box_proxy size.
constexpr int kMaxProxyFitSize = 4096;

struct BoxProxyFit {
  BoxProxy box;
  double open_fraction = 0.0;  ///< in [0, 1]
};

/// See the top of the file. Throws InvalidArgument naming the argument unless `at` is finite
/// and size in [1, kMaxProxyFitSize], and ("proxy fit: ...") when the hit points bound no box
/// (no environment surface is visible from `at`, or all visible ones lie in one plane of an
/// axis: the box is thinner there than 1e-5 of its largest side).
BoxProxyFit fit_box_proxy(const Scene& scene, const Vec3& at, int size = 64, int threads = 0);

/// The exact solid angle of texel (i, j) of a size x size cube face (any face: all alike).
double cube_texel_solid_angle(int size, int i, int j);

}  // namespace envmap
