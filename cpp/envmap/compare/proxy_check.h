#pragma once
/// The PROXY label (path_label.h, docs/compare.md): where the envmap mode reads a
/// parallax-corrected probe (environment/probe.h), the error may come from the proxy, not from
/// the map — the proxy box or sphere says the reflected ray meets a wall at a point where the
/// scene has none, or another one. The raytrace renderer cannot see this (it never reads the
/// probe), so the comparison tests it, per pixel, along the ray the envmap mode looks the probe
/// up for: the primary hit's mirror reflection.
///
/// THE TEST. For a ray leaving p along d, let P be the proxy's exit point
/// (Probe::proxy_exit: none when p is outside the proxy) and S the ray's first hit in the
/// scene (none when it escapes to the map). The proxy disagrees with the scene when
///   - P exists and S does not (the ray escapes where the proxy says it hits: an opening),
///   - S exists and P does not (it hits geometry where the proxy says it escapes), or
///   - both exist and |P - S| > kProxyTolerance * proxy_size(probe).
/// The tolerance is relative to the proxy's size (box: the length of its diagonal; sphere: its
/// diameter), far above float rounding of the two intersections (~1e-6 relative) and, seen
/// from a probe inside the proxy, a displacement of under ~2e-3 radian: below a texel of cube
/// faces up to ~700 texels across.
///
/// THE LABELS. A pixel is tested when its primary hit is a role=object Mirror or Glass and
/// the probe has box or sphere parallax. Its reflected ray starts at the hit point moved along
/// the normal by the raytrace renderer's offset (raytrace_renderer.h), and both the proxy
/// and the scene are intersected from there; if the scene's first hit
/// is a role=object object it is not tested (SELF / INTER explain it). Where the proxy
/// disagrees, the PROXY bit is added to the pixel's flags, and an AGREE or PARALLAX label
/// becomes PROXY (other labels name an earlier broken assumption of the dominant path and
/// stay).

#include <cstdint>
#include <optional>
#include <vector>

#include "envmap/core/types.h"
#include "envmap/environment/probe.h"
#include "envmap/render/render.h"
#include "envmap/scene/camera.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// The disagreement tolerance, relative to proxy_size() (see the top of the file).
constexpr float kProxyTolerance = 1e-3f;

/// The proxy's size: a box's diagonal length, a sphere's diameter; 0 without parallax.
float proxy_size(const Probe& probe);

/// Whether the proxy disagrees with the scene along the ray point + t dir (see the top of the
/// file); `scene_hit` is the ray's first hit point in the scene, nullopt if it escapes. Always
/// false without parallax.
bool proxy_disagrees(const Probe& probe, const Vec3& point, const Vec3& dir,
                     const std::optional<Vec3>& scene_hit);

/// Applies the test to every pixel of a comparison (see the top of the file). `raytrace` is
/// the raytrace render of `scene` through `camera` with the Position, Normal, ObjectId and
/// Depth AOVs (comparison_options() asks for them when the probe has parallax); `labels` and
/// `flags` (row-major, one per pixel) are updated in place. Deterministic for any `threads`.
/// Throws InvalidArgument if an AOV is missing or the sizes differ.
void label_proxy_errors(const Scene& scene, const Camera& camera, const Probe& probe,
                        const RenderResult& raytrace, int threads, std::vector<std::uint8_t>& labels,
                        std::vector<std::uint32_t>& flags);

}  // namespace envmap
