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
#include "envmap/render/render_profile.h"
#include "envmap/scene/scene.h"

namespace envmap {

constexpr int kTileSize = 16;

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
