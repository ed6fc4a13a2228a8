#include "envmap/render/options.h"

#include "envmap/core/error.h"

namespace envmap {

int aov_channels(Aov aov) {
  switch (aov) {
    case Aov::Depth:
    case Aov::ObjectId:
    case Aov::Label:
    case Aov::Flags:
      return 1;
    case Aov::Uv:
      return 2;
    default:
      return 3;
  }
}

void validate(const RenderOptions& options) {
  if (options.spp < 1 || options.spp > 4096) {
    throw InvalidArgument(concat("spp must be in [1, 4096], got ", options.spp));
  }
  if (options.threads < 0 || options.threads > 1024) {
    throw InvalidArgument(concat("threads must be 0 (all) or in [1, 1024], got ", options.threads));
  }
  if (options.aovs.bits() >> kAovCount) throw InvalidArgument("unknown AOV bit set in options.aovs");
  if (options.max_depth < 1 || options.max_depth > kMaxRaytraceDepth) {
    throw InvalidArgument(concat("max_depth must be in [1, ", kMaxRaytraceDepth, "], got ", options.max_depth));
  }
  if (options.probe && options.mode != Mode::EnvMap) {
    throw InvalidArgument(concat("probe applies to mode 'envmap' only, got mode '", mode_name(options.mode), "'"));
  }
  if (options.environment_at_infinity && options.mode != Mode::Raytrace) {
    throw InvalidArgument(concat("environment_at_infinity applies to mode 'raytrace' only, got mode '",
                                 mode_name(options.mode), "'"));
  }
  for (const Aov aov : {Aov::Label, Aov::Flags}) {
    if (options.aovs.contains(aov) && options.environment_at_infinity) {
      throw InvalidArgument(concat("AOV '", aov_name(aov),
                                   "' needs the scene's geometry: not with environment_at_infinity"));
    }
    if (options.aovs.contains(aov) && options.mode != Mode::Raytrace) {
      throw InvalidArgument(concat("AOV '", aov_name(aov), "' needs mode 'raytrace', got mode '",
                                   mode_name(options.mode), "'"));
    }
  }
}

}  // namespace envmap
