#pragma once
/// Renders a Scene through a Camera. The image is split into 16 x 16-pixel tiles processed
/// through core/parallel.h; each tile writes only its own pixels, so the result is
/// bit-identical for every thread count. Progress counts pixels (advanced per tile) and
/// cancellation is checked before each tile (Cancelled is thrown, no partial result).

#include <array>
#include <cstddef>

#include "envmap/core/progress.h"
#include "envmap/image/image.h"
#include "envmap/scene/camera.h"
#include "envmap/render/options.h"
#include "envmap/scene/scene.h"

namespace envmap {

constexpr int kTileSize = 16;

/// Where a render's time went, summed over all threads (so with T threads, about T times the
/// wall time), per stage of the tile loop (render.cpp): camera rays generated, primary rays
/// intersected (16-wide packets), and shaded (the mode's renderer: surface point, shading core,
/// map lookups; in raytrace mode also every secondary ray). Measured per tile pass with
/// std::chrono::steady_clock (three readings per 256 rays, a cost of well under 1%); never
/// changes the image. Divide by `rays` for ns per ray.
struct RenderProfile {
  double generate_ns = 0.0;
  double intersect_ns = 0.0;
  double shade_ns = 0.0;
  double rays = 0.0;  ///< primary rays (pixels x passes)
};

struct RenderResult {
  /// height x width x 3, float32, linear RGB radiance.
  Image image;
  /// Indexed by Aov; an empty Image for each AOV not requested, else height x width x
  /// aov_channels(aov) as documented in options.h.
  std::array<Image, kAovCount> aovs;
  RenderProfile profile;

  /// The AOV's image, or nullptr if it was not requested.
  const Image* aov(Aov aov) const {
    const Image& image = aovs[std::size_t(aov)];
    return image.empty() ? nullptr : &image;
  }
};

/// Throws InvalidArgument for invalid options or an empty scene, Cancelled if `progress` is
/// cancelled. `progress`, if given, is start()ed with width * height.
RenderResult render(const Scene& scene, const Camera& camera, const RenderOptions& options,
                    Progress* progress = nullptr);

}  // namespace envmap
