#include "envmap/material/material.h"

#include <cmath>

#include "envmap/core/error.h"
#include "envmap/core/enum_names.h"

namespace envmap {
namespace {

constexpr detail::NameTable<Role, 2> kRoles = {{"object", Role::Object}, {"environment", Role::Environment}};
constexpr detail::NameTable<SurfaceMapping, 4> kMappings = {{"uv", SurfaceMapping::UV},
                                                            {"cylindrical", SurfaceMapping::Cylindrical},
                                                            {"spherical", SurfaceMapping::Spherical},
                                                            {"cubic", SurfaceMapping::Cubic}};
constexpr detail::NameTable<TexEnv, 3> kTexEnvs = {
    {"modulate", TexEnv::Modulate}, {"decal", TexEnv::Decal}, {"blend", TexEnv::Blend}};
constexpr detail::NameTable<TexGen, 3> kTexGens = {
    {"none", TexGen::None}, {"sphere", TexGen::Sphere}, {"reflection", TexGen::Reflection}};

void check_color(const Color& c, const char* what, const char* field) {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(c[k]) && c[k] >= 0.0f)) {
      throw InvalidArgument(
          concat(what, ".", field, " must be finite and >= 0, got (", c.r, ", ", c.g, ", ", c.b, ")"));
    }
  }
}

struct Validator {
  const char* what;
  void operator()(const Mirror& m) const { check_color(m.tint, what, "tint"); }
  void operator()(const Glass& g) const {
    if (!(std::isfinite(g.ior) && g.ior > 0.0f)) {
      throw InvalidArgument(concat(what, ".ior must be finite and > 0, got ", g.ior));
    }
    check_color(g.tint, what, "tint");
    check_color(g.absorption, what, "absorption");
  }
  void operator()(const Phong& p) const {
    check_color(p.color, what, "color");
    check_color(p.specular, what, "specular");
    check_color(p.blend_color, what, "blend_color");
    if (!(std::isfinite(p.shininess) && p.shininess >= 0.0f && p.shininess <= 128.0f)) {
      throw InvalidArgument(concat(what, ".shininess must be in [0, 128], got ", p.shininess));
    }
    if (p.texture && (p.texture->empty() || p.texture->channels() > 4)) {
      throw InvalidArgument(concat(what, ".texture must be a non-empty image with 1 to 4 channels, got ",
                                   p.texture->channels(), " channels"));
    }
  }
  void operator()(const Diffuse& d) const { check_color(d.color, what, "color"); }
  void operator()(const Emissive& e) const { check_color(e.color, what, "color"); }
};

struct Kind {
  const char* operator()(const Mirror&) const { return "mirror"; }
  const char* operator()(const Glass&) const { return "glass"; }
  const char* operator()(const Phong&) const { return "phong"; }
  const char* operator()(const Diffuse&) const { return "diffuse"; }
  const char* operator()(const Emissive&) const { return "emissive"; }
};

}  // namespace

void validate(const Material& material, const char* what) { std::visit(Validator{what}, material); }

const char* material_kind(const Material& material) { return std::visit(Kind{}, material); }

void validate(const Light& light, const char* what) {
  const Vec3& p = light.position;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
    throw InvalidArgument(concat(what, ".position must be finite"));
  }
  check_color(light.ambient, what, "ambient");
  check_color(light.diffuse, what, "diffuse");
  check_color(light.specular, what, "specular");
}

Role parse_role(const std::string& name) { return detail::parse_name(kRoles, name, "role"); }
const char* role_name(Role role) { return detail::name_of(kRoles, role); }
SurfaceMapping parse_surface_mapping(const std::string& name) {
  return detail::parse_name(kMappings, name, "texture mapping");
}
const char* surface_mapping_name(SurfaceMapping mapping) { return detail::name_of(kMappings, mapping); }
TexEnv parse_tex_env(const std::string& name) { return detail::parse_name(kTexEnvs, name, "texenv"); }
const char* tex_env_name(TexEnv texenv) { return detail::name_of(kTexEnvs, texenv); }
TexGen parse_tex_gen(const std::string& name) { return detail::parse_name(kTexGens, name, "texgen"); }
const char* tex_gen_name(TexGen texgen) { return detail::name_of(kTexGens, texgen); }

}  // namespace envmap
