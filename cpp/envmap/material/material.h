#pragma once
/// Surface materials, the fixed-function light and object roles of a Scene.
///
/// Colours are linear RGB. What each material does in each render mode:
/// - Mirror:   tint * L_env(reflect(d, n)).
/// - Glass:    envmap mode: F * L_env(reflect(d, n)) + (1 - F) * tint * L_env(refract(d, n, 1/ior)),
///             F the exact unpolarised Fresnel reflectance at the hit (one interface only).
/// - Phong:    lit by the scene's Light with the OpenGL fixed-function lighting equation
///             (see material/lighting.h), optionally textured: the texture colour Ct (from the
///             surface `mapping`, or from `texgen`) is combined with the lit colour Cf by `texenv`.
///             Plus, after the texture stage, the environment through a Lambert lobe of albedo
///             `color`: raytrace: sampled with MIS and shadow rays, the path going on
///             (inter-reflection); envmap: color * E_SH9(n) / pi per pixel; fixed-function: the
///             same per vertex (docs/rough-materials.md).
/// - Diffuse:  Phong with no specular and no texture.
/// - Emissive: `color`, whatever the light and the environment.
/// - RoughMirror / RoughGlass: GGX microfacet conductor / dielectric (material/rough_bsdf.h);
///             the ray tracer samples them (docs/rough-materials.md). envmap mode, until
///             prefiltered lookups: Mirror / Glass's lookups with the cone spread widened by
///             the roughness (material/shading.h's rough_spread()). alpha = 0 is Mirror / Glass.

#include <cstddef>
#include <memory>
#include <string>
#include <variant>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/image/image.h"

namespace envmap {

/// A perfect mirror; `tint` multiplies the reflected radiance.
struct Mirror {
  Color tint{1.0f};
};

/// A dielectric of index of refraction `ior` (finite, > 0) in vacuum; `tint` multiplies the
/// transmitted radiance. `absorption` (per unit length, RGB, finite, >= 0; raytrace mode only,
/// which knows path lengths): Beer-Lambert attenuation exp(-absorption * length) of light
/// travelling inside.
struct Glass {
  float ior = 1.5f;
  Color tint{1.0f};
  Color absorption{0.0f};
};

/// A surface texture mapping (docs/conventions.md), evaluated in object space: UV reads the mesh's
/// per-vertex uvs (zero where the mesh has none; spheres use the uv-sphere parametrisation
/// of geometry/shapes.h at the exact hit); the others are the functions of
/// material/texture_mapping.h at the object-space hit point (axis +z through the origin):
/// Cylindrical with v over the object's bounding-box z range, Spherical the full sphere about
/// the origin, Cubic over the object's bounding box with the object-space normal.
enum class SurfaceMapping { UV, Cylindrical, Spherical, Cubic };
inline constexpr NameTable<SurfaceMapping, 4> kSurfaceMappingNames{"texture mapping",
                                                                   {{{"uv", SurfaceMapping::UV},
                                                                     {"cylindrical", SurfaceMapping::Cylindrical},
                                                                     {"spherical", SurfaceMapping::Spherical},
                                                                     {"cubic", SurfaceMapping::Cubic}}}};

/// OpenGL's texture environment modes (GL_TEXTURE_ENV_MODE), Ct texture, Cf lit fragment colour,
/// At texture alpha (1 for RGB textures), Cc the blend colour (GL_TEXTURE_ENV_COLOR):
/// Modulate: Ct * Cf.  Decal: Cf * (1 - At) + Ct * At.  Blend: Cf * (1 - Ct) + Cc * Ct.
enum class TexEnv { Modulate, Decal, Blend };
inline constexpr NameTable<TexEnv, 3> kTexEnvNames{
    "texenv", {{{"modulate", TexEnv::Modulate}, {"decal", TexEnv::Decal}, {"blend", TexEnv::Blend}}}};

/// OpenGL texture-coordinate generation: None (use `mapping`), Sphere (GL_SPHERE_MAP: the
/// material's texture is read as a sphere map at the (s, t) of docs/conventions.md from the eye-space
/// position and normal), Reflection (GL_REFLECTION_MAP: the eye-space reflection vector, turned
/// back to world space as by a texture matrix holding the inverse view rotation, looks up the
/// scene's environment map; `texture` is then unused).
enum class TexGen { None, Sphere, Reflection };
inline constexpr NameTable<TexGen, 3> kTexGenNames{
    "texgen", {{{"none", TexGen::None}, {"sphere", TexGen::Sphere}, {"reflection", TexGen::Reflection}}}};

/// Fixed-function (OpenGL 1.x) material: `color` is both ambient and diffuse reflectance
/// (GL_AMBIENT_AND_DIFFUSE), `specular` and `shininess` (exponent, in [0, 128] as OpenGL) the
/// specular term. `texture` (optional, shared, H x W x C with C = 1..4, linear) is addressed
/// like OpenGL with photo-like images: (s, t) = (0, 0) at the bottom-left corner, t = 1 at the
/// top row; bilinear; repeat for surface mappings, clamp-to-edge for sphere maps.
struct Phong {
  Color color{0.8f};
  Color specular{0.0f};
  float shininess = 32.0f;
  std::shared_ptr<const Image> texture;
  SurfaceMapping mapping = SurfaceMapping::UV;
  TexEnv texenv = TexEnv::Modulate;
  Color blend_color{0.0f};
  TexGen texgen = TexGen::None;
};

/// Lambertian reflectance lit by the Light (ambient + diffuse terms only).
struct Diffuse {
  Color color{0.8f};
};

/// Constant radiance.
struct Emissive {
  Color color{1.0f};
};

/// A rough conductor: GGX microfacets of roughness `alpha` (GGX alpha itself, finite, >= 0;
/// 0 is Mirror exactly), height-correlated Smith masking-shadowing; Fresnel 1, or, with
/// `conductor_fresnel`, the conductor Fresnel of complex index eta + i k (RGB, eta > 0, k >= 0);
/// `tint` multiplies the reflected radiance.
struct RoughMirror {
  float alpha = 0.1f;
  Color tint{1.0f};
  bool conductor_fresnel = false;
  Color eta{1.0f};
  Color k{0.0f};
};

/// A rough dielectric (Walter et al. 2007): GGX microfacets of roughness `alpha` (finite, >= 0;
/// 0 is Glass exactly) on an interface of index `ior` (finite, > 0) in vacuum, reflection and
/// transmission at both interfaces; `tint` multiplies transmitted light once, on entering.
struct RoughGlass {
  float ior = 1.5f;
  float alpha = 0.1f;
  Color tint{1.0f};
};

using Material = std::variant<Mirror, Glass, Phong, Diffuse, Emissive, RoughMirror, RoughGlass>;
/// Material kinds by variant index (scene files' "type", Python's class names lower-cased).
inline constexpr NameTable<std::size_t, 7> kMaterialKindNames{"material type",
                                                              {{{"mirror", 0},
                                                                {"glass", 1},
                                                                {"phong", 2},
                                                                {"diffuse", 3},
                                                                {"emissive", 4},
                                                                {"roughmirror", 5},
                                                                {"roughglass", 6}}}};
static_assert(kMaterialKindNames.size() == std::variant_size_v<Material>);

/// Throws InvalidArgument naming `what` and the field unless every colour is finite and >= 0,
/// Glass::ior and RoughGlass::ior are finite and > 0, every alpha is finite and >= 0, RoughMirror's
/// eta (when conductor_fresnel) finite and > 0, Phong::shininess is finite and in [0, 128], and a Phong texture,
/// if present, is non-empty with 1..4 channels.
void validate(const Material& material, const char* what = "material");

/// kMaterialKindNames' name of the material's kind: "mirror" | "glass" | "phong" | "diffuse" |
/// "emissive" | "roughmirror" | "roughglass".
inline const char* material_kind(const Material& material) { return kMaterialKindNames.name(material.index()); }

/// One positional light like GL_LIGHT0 (w = 1), in world space, no attenuation; its three
/// colours multiply the material's ambient, diffuse and specular reflectances.
struct Light {
  Vec3 position{5.0f, 5.0f, 5.0f};
  Color ambient{0.2f};
  Color diffuse{1.0f};
  Color specular{1.0f};
};

/// Throws InvalidArgument naming `what` unless position and colours are finite (colours >= 0).
void validate(const Light& light, const char* what = "light");

/// Object: a thing being studied. Environment: local environment geometry (a room); in the
/// envmap and fixed-function modes it is seen and shaded like any object but never occludes
/// environment lookups (those modes trace no secondary rays).
enum class Role { Object, Environment };
inline constexpr NameTable<Role, 2> kRoleNames{"role", {{{"object", Role::Object}, {"environment", Role::Environment}}}};

/// The tables' parse / name (InvalidArgument in core/name_table.h's style).
inline Role parse_role(const std::string& name) { return kRoleNames.parse(name); }
inline const char* role_name(Role role) { return kRoleNames.name(role); }
inline SurfaceMapping parse_surface_mapping(const std::string& name) { return kSurfaceMappingNames.parse(name); }
inline const char* surface_mapping_name(SurfaceMapping mapping) { return kSurfaceMappingNames.name(mapping); }
inline TexEnv parse_tex_env(const std::string& name) { return kTexEnvNames.parse(name); }
inline const char* tex_env_name(TexEnv texenv) { return kTexEnvNames.name(texenv); }
inline TexGen parse_tex_gen(const std::string& name) { return kTexGenNames.parse(name); }
inline const char* tex_gen_name(TexGen texgen) { return kTexGenNames.name(texgen); }

}  // namespace envmap
