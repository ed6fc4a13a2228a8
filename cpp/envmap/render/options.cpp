#include "envmap/render/options.h"

#include "envmap/core/error.h"
#include "envmap/core/enum_names.h"

namespace envmap {
namespace {

constexpr detail::NameTable<Mode, 4> kModes = {{"envmap", Mode::EnvMap},
                                               {"fixed-function", Mode::FixedFunction},
                                               {"raytrace", Mode::Raytrace},
                                               {"compare", Mode::Compare}};
constexpr detail::NameTable<Aov, kAovCount> kAovs = {{"depth", Aov::Depth},         {"normal", Aov::Normal},
                                                     {"position", Aov::Position},   {"object_id", Aov::ObjectId},
                                                     {"direction", Aov::Direction}, {"uv", Aov::Uv},
                                                     {"label", Aov::Label},         {"flags", Aov::Flags}};

}  // namespace

Mode parse_mode(const std::string& name) { return detail::parse_name(kModes, name, "render mode"); }
const char* mode_name(Mode mode) { return detail::name_of(kModes, mode); }
Aov parse_aov(const std::string& name) { return detail::parse_name(kAovs, name, "AOV"); }
const char* aov_name(Aov aov) { return detail::name_of(kAovs, aov); }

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
  for (const Aov aov : {Aov::Label, Aov::Flags}) {
    if (options.aovs.contains(aov) && options.mode != Mode::Raytrace) {
      throw InvalidArgument(concat("AOV '", aov_name(aov), "' needs mode 'raytrace', got mode '",
                                   mode_name(options.mode), "'"));
    }
  }
}

}  // namespace envmap
