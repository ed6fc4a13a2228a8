#pragma once
/// How to render: mode, filter, samples per pixel, threads, and which AOVs (per-pixel
/// auxiliary images) to produce beside the colour image.

#include <cstdint>
#include <memory>
#include <string>

#include "envmap/core/name_table.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/probe.h"

namespace envmap {

/// Largest RenderOptions::max_depth (the raytracer's fixed stack holds one frame per level).
constexpr int kMaxRaytraceDepth = 64;

/// EnvMap: classic per-pixel environment mapping (docs/architecture.md, step 4). FixedFunction: per-vertex
/// texgen and lighting interpolated across triangles, as OpenGL 1.x (docs/architecture.md, step 4).
/// Raytrace: true multi-bounce (Whitted) ray tracing (raytrace_renderer.h).
/// Compare: reserved for the comparison (compare.h); render() rejects it.
enum class Mode { EnvMap, FixedFunction, Raytrace, Compare };
inline constexpr NameTable<Mode, 4> kModeNames{"render mode",
                                               {{{"envmap", Mode::EnvMap},
                                                 {"fixed-function", Mode::FixedFunction},
                                                 {"raytrace", Mode::Raytrace},
                                                 {"compare", Mode::Compare}}}};

/// kModeNames.parse / .name (InvalidArgument in core/name_table.h's style).
inline Mode parse_mode(const std::string& name) { return kModeNames.parse(name); }
inline const char* mode_name(Mode mode) { return kModeNames.name(mode); }

/// AOVs, all of the pixel-centre primary ray (whatever spp), in world space:
/// - Depth (1 channel): distance along the unit primary ray to the hit; +infinity on a miss.
/// - Normal (3): unit shading normal, turned to face the ray; 0 on a miss.
/// - Position (3): hit point; 0 on a miss.
/// - ObjectId (1): the hit object's id (as float); -1 on a miss.
/// - Direction (3): the direction looked up in the environment map: the primary direction on a
///   miss, the reflected direction for Mirror and for Phong with texgen Reflection, the refracted
///   direction for Glass (the reflected one under total internal reflection); in fixed-function
///   mode the interpolated (unnormalised) vector; 0 where nothing is looked up.
/// - Uv (2): the texture coordinates (s, t) of a textured Phong material (surface mapping or
///   sphere-map texgen; interpolated per vertex in fixed-function mode); 0 elsewhere.
/// - Label (1): raytrace mode only: the path label code (path_label.h; never Proxy) as float.
/// - Flags (1): raytrace mode only: the path flag bits (path_label.h) as float (exact: < 2^24).
enum class Aov : std::uint32_t { Depth, Normal, Position, ObjectId, Direction, Uv, Label, Flags };
constexpr int kAovCount = 8;
inline constexpr NameTable<Aov, kAovCount> kAovNames{"AOV",
                                                     {{{"depth", Aov::Depth},
                                                       {"normal", Aov::Normal},
                                                       {"position", Aov::Position},
                                                       {"object_id", Aov::ObjectId},
                                                       {"direction", Aov::Direction},
                                                       {"uv", Aov::Uv},
                                                       {"label", Aov::Label},
                                                       {"flags", Aov::Flags}}}};

/// kAovNames.parse / .name.
inline Aov parse_aov(const std::string& name) { return kAovNames.parse(name); }
inline const char* aov_name(Aov aov) { return kAovNames.name(aov); }
/// Channels of the AOV's image (1, 2 or 3).
int aov_channels(Aov aov);

/// A set of AOVs as a bit mask (bit k = Aov k).
class AovSet {
 public:
  AovSet() = default;
  AovSet& add(Aov aov) {
    m_bits |= 1u << unsigned(aov);
    return *this;
  }
  bool contains(Aov aov) const { return (m_bits >> unsigned(aov)) & 1u; }
  bool empty() const { return m_bits == 0; }
  std::uint32_t bits() const { return m_bits; }

 private:
  std::uint32_t m_bits = 0;
};

/// How the ray tracer follows a smooth dielectric's two lobes. Split: both, weighted by F and
/// 1 - F (Whitted; deterministic, noise-free at 1 spp). Sample: one, reflection with
/// probability F (as Mitsuba 3 and pbrt-v4 do; unbiased, noisy; equal work per path for
/// comparisons with them). The envmap and fixed-function modes read both lobes of their one
/// interface exactly whatever this says.
enum class FresnelMode { Split, Sample };
inline constexpr NameTable<FresnelMode, 2> kFresnelModeNames{
    "fresnel mode", {{{"split", FresnelMode::Split}, {"sample", FresnelMode::Sample}}}};

struct RenderOptions {
  Mode mode = Mode::EnvMap;
  /// Environment-map filter. Trilinear picks the mip level from a ray-cone footprint.
  Filter filter = Filter::Bilinear;
  /// Samples per pixel in [1, 4096] (box-filtered mean over the pattern of Camera::sample_offset).
  int spp = 1;
  /// Worker threads: 0 = all hardware threads, otherwise in [1, 1024]. Output is bit-identical
  /// for every value.
  int threads = 0;
  AovSet aovs;
  /// Raytrace mode: most surface interactions of a path (the primary hit is the first), in
  /// [1, kMaxRaytraceDepth].
  int max_depth = 8;
  /// Envmap mode: if set, secondary lookups read this probe (parallax-corrected) instead of
  /// the scene's environment; primary misses still read the scene's environment.
  std::shared_ptr<const Probe> probe;
  /// Raytrace mode: how glass's reflection and transmission are followed (FresnelMode).
  FresnelMode fresnel = FresnelMode::Split;
  /// Raytrace mode with fresnel Sample: the random numbers' seed (core/rng.h); the image is a
  /// pure function of it (and of the scene and options), whatever the thread count.
  std::uint32_t seed = 0;
  /// Raytrace mode: the environment at infinity, the reference of the error decomposition
  /// (docs/compare.md): every ray after the primary hit reads the map directly and is never
  /// intersected with the scene, nor is any shadow ray (the rough / Lambert next-event
  /// estimate and the point light's shadow ray see no geometry). The first bounce is sampled
  /// exactly as without it (same BSDF sampling and MIS), so it is the prefilter-free Monte
  /// Carlo of what the envmap mode approximates. max_depth is then ignored (1); the label and
  /// flags AOVs cannot be asked for.
  bool environment_at_infinity = false;
};

/// Throws InvalidArgument naming the field unless spp, threads and max_depth are in range and
/// the label/flags AOVs are asked of, and a probe given to, the raytrace / envmap mode only.
void validate(const RenderOptions& options);

}  // namespace envmap
