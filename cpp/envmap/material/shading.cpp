#include "envmap/material/shading.h"

#include <algorithm>
#include <cstddef>
#include <variant>

#include "envmap/core/error.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/material/dfg_table.h"
#include "envmap/material/microfacet.h"
#include "envmap/material/optics.h"
#include "envmap/material/texturing.h"

namespace envmap {
namespace {

// Sets `lobe` field by field: building a Lobe and copying it in made the copy's 16-byte loads
// wait for the 8-byte stores that built it (no store forwarding), most of a mirror's time.
void set_lobe(Lobe& lobe, const Vec3& direction, float fresnel, const Color& tint, float spread, LobeKind kind) {
  lobe.direction = direction;
  lobe.fresnel = fresnel;
  lobe.tint = tint;
  lobe.spread = spread;
  lobe.kind = kind;
  lobe.alpha = 0.0f;
}

void mirror(const Mirror& m, const ShadingFrame& frame, const Vec3& d, const RayCone& cone, Interaction& out) {
  out.direction = reflect(d, frame.normal);
  set_lobe(out.lobes[0], out.direction, 1.0f, m.tint, reflected_spread(cone, frame.curvature), LobeKind::Reflection);
  out.lobe_count = 1;
}

void glass(const Glass& g, const ShadingFrame& frame, const Vec3& d, const RayCone& cone, GlassTint glass_tint,
           Interaction& out) {
  // Entering from outside: eta = 1 / ior; a ray that hits a back face is leaving the glass.
  const float n1 = frame.front_face ? 1.0f : g.ior, n2 = frame.front_face ? g.ior : 1.0f;
  const float eta = n1 / n2;
  const Vec3& n = frame.normal;
  const float cos_i = std::clamp(-glm::dot(n, d), 0.0f, 1.0f);
  const Vec3 reflected = reflect(d, n);
  const Refraction<float> refracted = refract(d, n, eta);
  const float f = refracted.tir ? 1.0f : fresnel(cos_i, n1, n2);
  out.tir = refracted.tir;
  out.transmission_tint = glass_tint == GlassTint::Entering && !frame.front_face ? Color(1.0f) : g.tint;
  set_lobe(out.lobes[0], reflected, f, Color(1.0f), reflected_spread(cone, frame.curvature), LobeKind::Reflection);
  out.lobe_count = 1;
  out.direction = reflected;
  if (refracted.tir) return;
  set_lobe(out.lobes[1], refracted.direction, 1.0f - f, out.transmission_tint,
           refracted_spread(cone, eta, frame.curvature), LobeKind::Transmission);
  out.lobe_count = 2;
  out.direction = refracted.direction;
}

void rough_mirror(const RoughMirror& m, const ShadingFrame& frame, const Vec3& d, const RayCone& cone,
                  Interaction& out) {
  mirror(Mirror{m.tint}, frame, d, cone, out);
  if (m.conductor_fresnel) {
    const float cos_i = std::clamp(-glm::dot(frame.normal, d), 0.0f, 1.0f);
    out.lobes[0].tint *= fresnel_conductor(cos_i, m.eta, m.k);
  }
  if (m.alpha == 0.0f) return;
  out.lobes[0].alpha = m.alpha;
  out.lobes[0].spread = rough_spread(out.lobes[0].spread, m.alpha);
  RoughBsdf& bsdf = out.bsdf.emplace();
  bsdf.kind = BsdfKind::RoughConductor;
  bsdf.normal = frame.normal;
  bsdf.alpha = m.alpha;
  bsdf.conductor_fresnel = m.conductor_fresnel;
  bsdf.eta_c = m.eta;
  bsdf.k_c = m.k;
  bsdf.tint = m.tint;
}

void rough_glass(const RoughGlass& g, const ShadingFrame& frame, const Vec3& d, const RayCone& cone,
                 GlassTint glass_tint, Interaction& out) {
  glass(Glass{g.ior, g.tint, Color(0.0f)}, frame, d, cone, glass_tint, out);
  if (g.alpha == 0.0f) return;
  for (int k = 0; k < out.lobe_count; ++k) {
    out.lobes[k].alpha = g.alpha;
    out.lobes[k].spread = rough_spread(out.lobes[k].spread, g.alpha);
  }
  RoughBsdf& bsdf = out.bsdf.emplace();
  bsdf.kind = BsdfKind::RoughDielectric;
  bsdf.normal = frame.normal;
  bsdf.alpha = g.alpha;
  bsdf.eta = frame.front_face ? g.ior : 1.0f / g.ior;
  bsdf.transmission_tint = out.transmission_tint;
}

// Diffuse / Phong: lit by the Light with `surface`, and by the environment through the Lambert
// lobe of albedo `albedo` (the BSDF the ray tracer samples; the envmap modes' SH irradiance).
void lit(const LitSurface& surface, const Color& albedo, const ShadingFrame& frame, Interaction& out) {
  out.lit.emplace().surface = surface;
  RoughBsdf& bsdf = out.bsdf.emplace();
  bsdf.kind = BsdfKind::Lambert;
  bsdf.normal = frame.normal;
  bsdf.tint = albedo;
}

void phong(const Phong& p, const ShadingFrame& frame, const Vec3& d, const RayCone& cone, Interaction& out) {
  lit({p.color, p.specular, p.shininess}, p.color, frame, out);
  TextureStage& stage = out.lit->texture;
  stage.texenv = p.texenv;
  stage.blend_color = p.blend_color;
  if (p.texgen == TexGen::Reflection) {  // a texture lookup in the environment, not a ray: no lobe
    stage.source = TextureStage::Source::Environment;
    stage.direction = reflect(d, frame.normal);
    stage.spread = reflected_spread(cone, frame.curvature);
    out.direction = stage.direction;
  } else if (p.texture) {
    stage.source = TextureStage::Source::Image;
    stage.image = p.texture.get();
    stage.sphere_map = p.texgen == TexGen::Sphere;
    stage.mapping = p.mapping;
    stage.repeat = !stage.sphere_map;
  }
}

}  // namespace

Interaction interact(const Material& material, const ShadingFrame& frame, const Vec3& incident, const RayCone& cone,
                     GlassTint glass_tint) {
  Interaction out;
  if (const auto* m = std::get_if<Mirror>(&material)) {
    mirror(*m, frame, incident, cone, out);
  } else if (const auto* g = std::get_if<Glass>(&material)) {
    glass(*g, frame, incident, cone, glass_tint, out);
  } else if (const auto* p = std::get_if<Phong>(&material)) {
    phong(*p, frame, incident, cone, out);
  } else if (const auto* diffuse = std::get_if<Diffuse>(&material)) {
    lit({diffuse->color, Color(0.0f), 0.0f}, diffuse->color, frame, out);
  } else if (const auto* emissive = std::get_if<Emissive>(&material)) {
    out.emission = emissive->color;
  } else if (const auto* rm = std::get_if<RoughMirror>(&material)) {
    rough_mirror(*rm, frame, incident, cone, out);
  } else if (const auto* rg = std::get_if<RoughGlass>(&material)) {
    rough_glass(*rg, frame, incident, cone, glass_tint, out);
  }
  return out;
}

SplitSum split_sum(const Interaction& in, int k, const Vec3& incident) {
  const Lobe& lobe = in.lobes[std::size_t(k)];
  SplitSum out;
  const float smooth_spread = std::max(0.0f, lobe.spread - rough_spread(0.0f, lobe.alpha));
  out.alpha = std::max(lobe.alpha, std::tan(std::min(smooth_spread, kPi) / 4.0f));
  if (lobe.kind == LobeKind::Transmission) {
    out.weight = lobe.weight();
    return out;
  }
  if (!in.bsdf) throw Error("split_sum: the lobe is rough but the interaction has no BSDF");
  const RoughBsdf& bsdf = *in.bsdf;
  const float n_dot_v = std::max(0.01f, std::abs(glm::dot(bsdf.normal, incident)));
  const DfgValue dfg = dfg_lookup(n_dot_v, lobe.alpha);
  const float scale = float(dfg.scale), bias = float(dfg.bias);
  if (bsdf.kind == BsdfKind::RoughConductor) {
    const Color f0 = bsdf.conductor_fresnel ? fresnel_conductor(1.0f, bsdf.eta_c, bsdf.k_c) : Color(1.0f);
    out.weight = bsdf.tint * (f0 * scale + Color(bias));
  } else {
    const float r = (bsdf.eta - 1.0f) / (bsdf.eta + 1.0f);
    const float f0 = in.tir ? 1.0f : r * r;
    out.weight = Color(f0 * scale + bias);
  }
  return out;
}

bool is_lit(const Material& material) {
  return std::holds_alternative<Phong>(material) || std::holds_alternative<Diffuse>(material);
}

Color sh_diffuse(const RoughBsdf& lambert, const std::vector<std::array<double, 3>>& sh, const Vec3& n) {
  const std::array<double, 3> e = sh_irradiance_at(sh, DVec3(n));
  return lambert.tint * Color(float(e[0] / kPiD), float(e[1] / kPiD), float(e[2] / kPiD));
}

bool uses_surface_mapping(const Material& material) {
  const auto* p = std::get_if<Phong>(&material);
  return p && p->texture && p->texgen == TexGen::None;
}

Color texture_stage(const TextureStage& stage, const Color& lit, const Vec4& texel) {
  if (stage.source == TextureStage::Source::None) return lit;
  return apply_tex_env(stage.texenv, lit, texel, stage.blend_color);
}

Vec4 sample_stage(const TextureStage& stage, const Vec2& st) { return sample_texture(*stage.image, st, stage.repeat); }

}  // namespace envmap
