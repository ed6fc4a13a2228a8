#include "envmap/render/overrides.h"

namespace envmap {

void apply(const RenderOverrides& overrides, Camera& camera, RenderOptions& options,
           const std::shared_ptr<const Probe>& declared_probe) {
  if (overrides.mode) options.mode = *overrides.mode;
  if (overrides.filter) options.filter = *overrides.filter;
  if (overrides.spp) options.spp = *overrides.spp;
  if (overrides.threads) options.threads = *overrides.threads;
  if (overrides.max_depth) options.max_depth = *overrides.max_depth;
  if (overrides.fresnel) options.fresnel = *overrides.fresnel;
  if (overrides.seed) options.seed = *overrides.seed;
  if (overrides.aovs) options.aovs = *overrides.aovs;
  // The declared probe is read by the envmap mode only.
  options.probe = options.mode == Mode::EnvMap ? declared_probe : nullptr;
  validate(options);
  if (overrides.width || overrides.height) {
    camera = Camera::look_at(camera.eye(), camera.target(), camera.up(), camera.fov_y_degrees(),
                             overrides.width.value_or(camera.width()), overrides.height.value_or(camera.height()));
  }
}

}  // namespace envmap
