#pragma once
/// How to render: mode, filter, samples per pixel, threads, and which AOVs (per-pixel
/// auxiliary images) to produce beside the colour image.

#include <cstdint>
#include <string>

#include "envmap/environment/environment_map.h"

namespace envmap {

/// EnvMap: classic per-pixel environment mapping (DESIGN.md §4.1). FixedFunction: per-vertex
/// texgen and lighting interpolated across triangles, as OpenGL 1.x (DESIGN.md §4.2).
/// (Raytrace and Compare are to come; their names are reserved.)
enum class Mode { EnvMap, FixedFunction };

/// "envmap" | "fixed-function"; throws InvalidArgument listing them otherwise.
Mode parse_mode(const std::string& name);
const char* mode_name(Mode mode);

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
enum class Aov : std::uint32_t { Depth, Normal, Position, ObjectId, Direction, Uv };
constexpr int kAovCount = 6;

/// "depth" | "normal" | "position" | "object_id" | "direction" | "uv"; throws InvalidArgument
/// listing them otherwise.
Aov parse_aov(const std::string& name);
const char* aov_name(Aov aov);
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
};

/// Throws InvalidArgument naming the field unless spp and threads are in range.
void validate(const RenderOptions& options);

}  // namespace envmap
