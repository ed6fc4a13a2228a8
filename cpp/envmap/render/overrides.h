#pragma once
/// Front-end overrides of a scene file's render settings: the flags of `envmap-render` and of
/// `envmap render` (python/envmap/cli.py) applied in one place, so both front ends agree.

#include <cstdint>
#include <memory>
#include <optional>

#include "envmap/environment/environment_map.h"
#include "envmap/environment/probe.h"
#include "envmap/render/options.h"
#include "envmap/scene/camera.h"

namespace envmap {

/// What a front end replaces; every unset field keeps the scene file's value.
struct RenderOverrides {
  std::optional<Mode> mode;
  std::optional<Filter> filter;
  std::optional<int> spp;
  std::optional<int> threads;
  std::optional<int> max_depth;
  std::optional<FresnelMode> fresnel;
  std::optional<std::uint32_t> seed;
  /// Replaces the whole set (the file's AOVs are not kept).
  std::optional<AovSet> aovs;
  /// Image size in pixels; the camera keeps its view (eye, target, up, fov_y).
  std::optional<int> width;
  std::optional<int> height;
};

/// Applies `overrides` to the options and camera read from a scene file: gives the options the
/// file's declared probe (null if none) in envmap mode and no probe in the other modes
/// (whichever mode the file names), validate()s them, then remakes the camera at the new size
/// (Camera::look_at checks it). Throws InvalidArgument as those do.
void apply(const RenderOverrides& overrides, Camera& camera, RenderOptions& options,
           const std::shared_ptr<const Probe>& declared_probe);

}  // namespace envmap
