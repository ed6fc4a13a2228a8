#pragma once
/// The one shading core: what a material does where a ray meets it, shared by the three
/// renderers (envmap, raytrace, fixed-function). interact() turns (material, surface, incident
/// direction, ray cone) into an Interaction: the specular lobes light arrives along, the
/// emission, the fixed-function reflectances and the texture stage. The renderers differ only
/// in what they do with it: the envmap mode looks every lobe up in the map (or probe), the ray
/// tracer follows every lobe as a child ray (its path bookkeeping: media, dominance, labels,
/// stays in render/), the fixed-function mode evaluates this per vertex in eye space and
/// interpolates.
///
/// Rough (GGX microfacet) lobes: RoughMirror and RoughGlass fill the same lobes as Mirror and
/// Glass about the mirror / refracted direction, with the lobe's `alpha` and a spread widened
/// by rough_spread(), and describe their BSDF in Interaction::bsdf. The envmap mode reads rough
/// lobes from the GGX-prefiltered map (of the probe's map, with a probe) with split_sum()'s
/// roughness and weight; the ray tracer samples the BSDF
/// instead (render/rough_sampling.h). alpha = 0 makes exactly Mirror's / Glass's lobes.

/// Conventions are optics.h's: `incident` points toward the surface, the frame's normal faces
/// against it (dot <= 0; the fixed-function mode, one-sided like OpenGL, passes its
/// unflipped vertex normals and so relies on reflect() not caring about the sign).
/// Nothing here allocates; everything is safe to call from many threads.

#include <array>
#include <cmath>
#include <vector>

#include "envmap/core/trivial_optional.h"
#include "envmap/core/types.h"
#include "envmap/image/image.h"
#include "envmap/material/lighting.h"
#include "envmap/material/material.h"
#include "envmap/material/rough_bsdf.h"

namespace envmap {

/// The local surface a ray meets, as far as shading cares.
struct ShadingFrame {
  Vec3 normal{0.0f, 0.0f, 1.0f};  ///< unit shading normal, facing against the incident ray
  bool front_face = true;         ///< the ray arrives from outside (decides n1/n2 for Glass)
  float curvature = 0.0f;         ///< |dn/ds| at the point (0 = flat, or unknown)
};

/// A ray cone (Akenine-Möller et al. 2019, "Texture level of detail strategies for real-time
/// ray tracing") at a surface: `width` its width there, `spread` its spread angle (radians).
/// A primary ray of a camera stands for a cone of spread a = Camera::pixel_spread_angle(),
/// width w = a t at distance t (plus the width it started with, for secondary rays).
struct RayCone {
  float width = 0.0f;
  float spread = 0.0f;
};

/// The spread of the cone after a mirror reflection off a surface of curvature k:
/// a + 2 k w (the normal turns by k w across the footprint, the reflection by twice that).
/// It is the cone_angle of the Trilinear lookup (Nearest and Bilinear ignore it), so a curved
/// mirror reads a coarser level instead of aliasing.
inline float reflected_spread(const RayCone& cone, float curvature) {
  return cone.spread + 2.0f * curvature * cone.width;
}

/// The spread after refraction with eta = n1 / n2 through a surface of curvature k:
/// a + |1 - eta| k w (the small-angle deviation at normal incidence).
inline float refracted_spread(const RayCone& cone, float eta, float curvature) {
  return cone.spread + std::abs(1.0f - eta) * curvature * cone.width;
}

/// The interim envmap-mode rule for a rough lobe of GGX `alpha`: the smooth lobe's spread plus
/// 4 atan(alpha), the apex of the cone of mirror directions about the lobe's centre that a
/// microfacet normal tilted by the distribution's characteristic angle atan(alpha) reaches
/// (a reflection turns by twice the normal's tilt). 0 for alpha = 0.
inline float rough_spread(float smooth_spread, float alpha) { return smooth_spread + 4.0f * std::atan(alpha); }

enum class LobeKind { Reflection, Transmission };

/// One direction light arrives along, and what it is multiplied by. The weight is kept as
/// its two factors so that each renderer multiplies in the order it always has (exact
/// results): `fresnel` (F, 1 - F, or 1) and `tint` (a colour, 1 where untinted).
struct Lobe {
  Vec3 direction{0.0f};  ///< unit, leaving the surface
  Color tint{1.0f};
  float spread = 0.0f;   ///< the cone spread of the lookup / child ray along `direction`
  LobeKind kind = LobeKind::Reflection;
  float alpha = 0.0f;    ///< GGX roughness of the lobe; 0 = a perfectly specular (delta) lobe
  // Apart from `tint`: beside it, weight() read the two as one 8-byte word, which straddles the
  // two stores that wrote them and so waited for both to retire (no store forwarding).
  float fresnel = 1.0f;

  /// fresnel * tint: what the radiance along `direction` is multiplied by.
  Color weight() const { return fresnel * tint; }
};

/// The texture stage of a Phong material (the OpenGL texture unit).
struct TextureStage {
  enum class Source {
    None,         ///< untextured: the lit colour is the result
    Environment,  ///< texgen Reflection: the environment read along `direction`
    Image,        ///< `image` read at (s, t) from `texgen` (Sphere or None = `mapping`)
  };
  Source source = Source::None;
  TexEnv texenv = TexEnv::Modulate;
  Color blend_color{0.0f};
  Vec3 direction{0.0f};        ///< Environment: the reflection vector
  float spread = 0.0f;         ///< Environment: its cone spread
  const Image* image = nullptr;  ///< Image: the material's texture (shared; outlives the scene)
  bool sphere_map = false;     ///< Image: texgen Sphere (eye-space sphere map, clamped) vs `mapping`
  SurfaceMapping mapping = SurfaceMapping::UV;  ///< Image, not sphere_map: the surface mapping
  bool repeat = true;          ///< Image: GL_REPEAT (surface mappings) vs clamp-to-edge (sphere maps)
};

/// How Glass tints its transmitted lobe. The envmap mode models the whole passage through the
/// glass at its one interface, so it tints at every hit (front or back face); the ray tracer
/// follows both interfaces and tints once, when entering (tint = transmittance of a passage).
enum class GlassTint { EveryInterface, Entering };

/// What a lit material (Phong, Diffuse) adds to its interaction.
struct LitShading {
  LitSurface surface;    ///< the lighting equation's reflectances (lighting.h)
  TextureStage texture;  ///< Phong: applied to the lit colour by texture_stage(); Diffuse: none
};

/// Everything a renderer needs from a material at one point. What only some materials have is a
/// TrivialOptional, so that making one (at every hit) initialises the ~130 bytes every material
/// uses, not ~300.
struct Interaction {
  std::array<Lobe, 2> lobes;  ///< lobes[0, lobe_count): Mirror 1, Glass 2 (1 under TIR), else 0
  int lobe_count = 0;
  bool tir = false;          ///< Glass: total internal reflection (the one lobe reflects, weight 1)
  Vec3 direction{0.0f};      ///< the AOV direction: reflected (Mirror, Glass under TIR, Phong
                             ///< texgen Reflection), refracted (Glass), else zero
  Color transmission_tint{1.0f};  ///< Glass: the transmitted tint, also under TIR (fixed-function
                                  ///< interpolates Fresnel weights across vertices that may disagree)
  Color emission{0.0f};      ///< Emissive: its colour
  /// Phong / Diffuse: lit by the scene's light with lit->surface, and by the environment
  /// through `bsdf` (Lambert, albedo = the colour). Empty for the other materials.
  TrivialOptional<LitShading> lit;
  TrivialOptional<RoughBsdf> bsdf;  ///< rough or lit: the BSDF the ray tracer samples (about frame.normal)

  /// RoughMirror / RoughGlass with alpha > 0: `bsdf` describes them (a BSDF without the lit part).
  bool rough() const { return bsdf && !lit; }
};

/// The interaction of a ray travelling along `incident` (unit) with `material` at `frame`,
/// its cone `cone` at the point. Glass: n1/n2 = 1/ior on a front face, ior/1 on a back face;
/// lobes[0] the reflection (weight F, exact Fresnel), lobes[1] the transmission (1 - F, tinted
/// per `glass_tint`); under TIR only lobes[0], weight 1. RoughMirror: Mirror's lobe times the
/// conductor Fresnel at the hit (if any); RoughGlass: Glass's lobes; both with alpha and
/// rough_spread().
Interaction interact(const Material& material, const ShadingFrame& frame, const Vec3& incident,
                     const RayCone& cone, GlassTint glass_tint = GlassTint::EveryInterface);

/// The split sum (Karis 2013) of rough lobe `k` of `in` (lobe alpha > 0) for a ray along
/// `incident`: the prefiltered radiance at the lobe's direction for `alpha` times `weight`.
/// alpha = max(lobe alpha, tan(s / 4)), s the lobe's ray-cone spread without rough_spread()'s
/// term (the roughness whose lobe is as wide as the cone; whichever is blurrier). weight, with
/// (scale, bias) = dfg_lookup(n.v, lobe alpha), n.v = |n . incident| clamped to >= 0.01:
///   RoughMirror: tint (F0 scale + bias), F0 = the conductor Fresnel at normal incidence (1
///   without conductor_fresnel);
///   RoughGlass reflection: F0 scale + bias, F0 = ((eta - 1) / (eta + 1))^2 (1 under TIR);
///   RoughGlass transmission: the lobe's own weight, (1 - F(cos_i)) tint (the exact Fresnel at
///   the macro normal), read at the refracted direction with the lobe's alpha (the refracted
///   lobe's width is not rescaled by eta: an approximation docs/glossy.md measures).
struct SplitSum {
  float alpha = 0.0f;
  Color weight{0.0f};
};
SplitSum split_sum(const Interaction& in, int k, const Vec3& incident);

/// Whether `material` is lit (Phong, Diffuse): by the Light, and by the environment through
/// its Lambert lobe (Interaction::lit).
bool is_lit(const Material& material);

/// The environment's share of a lit surface's radiance in the envmap and fixed-function modes:
/// albedo E(n) / pi, E the SH9 irradiance `sh` (environment/sh_irradiance.h) at unit world
/// normal n (the radiance of a Lambertian of albedo rho under irradiance E is rho E / pi).
Color sh_diffuse(const RoughBsdf& lambert, const std::vector<std::array<double, 3>>& sh, const Vec3& n);

/// Whether shading `material` reads a surface texture mapping (needs object-space data at the
/// hit: Phong with a texture and texgen None).
bool uses_surface_mapping(const Material& material);

/// The texture environment of `stage` applied to the lit colour `lit` with texel `texel`
/// (the environment radiance with alpha 1 for Source::Environment; sample_stage() for Image).
/// Source::None returns `lit`.
Color texture_stage(const TextureStage& stage, const Color& lit, const Vec4& texel);

/// The stage's image (Source::Image) read at (s, t), bilinear, wrapping per `repeat`.
Vec4 sample_stage(const TextureStage& stage, const Vec2& st);

}  // namespace envmap
