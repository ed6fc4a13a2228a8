#pragma once
/// Probes declared in scene files (scene_file.h, docs/scene-format.md "probe"): captured with
/// capture.h when the scene loads, and cached on disk by a content hash.
///
/// The cache key is FNV-1a 64 over (see probe_cache.cpp and docs/scene-format.md):
///   kProbeCacheVersion and ENVMAP_VERSION; the capture parameters (at, size, exclude_objects,
///   max_depth, filter, spp); `scene_text`, the caller's canonical JSON of everything else the
///   capture sees (the light and the objects it can hit, scene_file/probe_declaration.cpp); the
///   environment map's layout, sizes, view (sphere maps) and level-0 float bytes; for every
///   object the capture can hit, its world-space mesh bytes and its texture's float bytes.
/// Parallax and proxy are not hashed: they change how the map is read, not what it holds.
/// A cache file is "<folder>/<16 hex digits>.exr", a 6N x N strip (map_io.h) written with
/// write_image (atomic). A file that cannot be read or has the wrong shape is ignored and
/// overwritten by a fresh capture; a folder that cannot be created or written only disables
/// the cache (the probe is still captured).

#include <cstdint>
#include <memory>
#include <string>

#include "envmap/environment/environment_map.h"
#include "envmap/environment/probe.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// Bumped whenever a capture's pixels change for the same inputs (a raytracer change).
constexpr int kProbeCacheVersion = 1;

/// A declared probe as loaded.
struct DeclaredProbe {
  ProbeDeclaration declaration;
  std::shared_ptr<const Probe> probe;
  /// The content hash, 16 lower-case hex digits.
  std::string hash;
  /// The cache file ("" if there is no cache folder), and whether the map was read from it.
  std::string cache_file;
  bool from_cache = false;
};

/// The cache folder: $ENVMAP_CACHE_DIR if set and non-empty, else $XDG_CACHE_HOME/envmap/probes,
/// else $HOME/.cache/envmap/probes; "" if none of them is set.
std::string probe_cache_dir();

/// The content hash of the capture `declaration` makes of `scene` (see the top of the file).
std::string probe_content_hash(const Scene& scene, const ProbeDeclaration& declaration,
                               const std::string& scene_text);

/// Reads the capture from the cache or captures it (threads: as RenderOptions::threads) and
/// caches it; wraps it in a Probe with the declared parallax, which keeps `declaration`
/// (Probe::declaration()). ProbeDeclaration is in environment/probe.h. Throws what capture() and Probe
/// throw (InvalidArgument).
DeclaredProbe load_declared_probe(const Scene& scene, const ProbeDeclaration& declaration,
                                  const std::string& scene_text, int threads = 0);

}  // namespace envmap
