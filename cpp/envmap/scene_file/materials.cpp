// Materials: parse and write (parts.h). A Phong texture is an image source (sources.h).
#include <cstdint>
#include <limits>
#include <string>
#include <variant>

#include "envmap/scene_file/parts.h"
#include "envmap/scene_file/scene_file.h"
#include "envmap/scene_file/sources.h"

namespace envmap::scene_file {

namespace {


Phong parse_phong(const Node& node) {
  node.object(
      {"type", "color", "specular", "shininess", "texture", "mapping", "texenv", "blend_color", "texgen"});
  Phong m;
  if (node.has("color")) m.color = node["color"].color();
  if (node.has("specular")) m.specular = node["specular"].color();
  if (node.has("shininess"))
    m.shininess = float(node["shininess"].number(0.0, 128.0, false, "a number in [0, 128]"));
  if (node.has("texture")) {
    const Node texture = node["texture"];
    const ImageSource source = parse_image_source(texture, true);
    m.texture = texture.checked([&] { return make_texture(source); });
  }
  if (node.has("mapping")) m.mapping = node["mapping"].choice(kSurfaceMappingNames);
  if (node.has("texenv")) m.texenv = node["texenv"].choice(kTexEnvNames);
  if (node.has("blend_color")) m.blend_color = node["blend_color"].color();
  if (node.has("texgen")) m.texgen = node["texgen"].choice(kTexGenNames);
  return m;
}

float alpha(const Node& node) {
  return float(node.number(0.0, std::numeric_limits<double>::infinity(), false, "a number >= 0 (GGX alpha)"));
}

// eta and k: the conductor's complex index (RGB); k without eta is an error, eta alone has k = 0.
RoughMirror parse_rough_mirror(const Node& node) {
  node.object({"type", "alpha", "tint", "eta", "k"});
  RoughMirror m;
  if (node.has("alpha")) m.alpha = alpha(node["alpha"]);
  if (node.has("tint")) m.tint = node["tint"].color();
  if (node.has("k") && !node.has("eta")) node["k"].fail("needs \"eta\" too (the complex index eta + i k)");
  if (node.has("eta")) {
    m.conductor_fresnel = true;
    m.eta = node["eta"].color();
    if (!(m.eta.r > 0.0f && m.eta.g > 0.0f && m.eta.b > 0.0f)) node["eta"].expected("an RGB colour > 0");
    if (node.has("k")) m.k = node["k"].color();
  }
  return m;
}

}  // namespace

Material parse_material(const Node& node) {
  if (!node.json().is_object()) node.expected("an object");
  const std::string type = node["type"].name(kMaterialKindNames.names(), kMaterialKindNames.what());
  if (type == "mirror") {
    node.object({"type", "tint"});
    Mirror m;
    if (node.has("tint")) m.tint = node["tint"].color();
    return m;
  }
  if (type == "glass") {
    node.object({"type", "ior", "tint", "absorption"});
    Glass m;
    if (node.has("ior")) m.ior = node["ior"].positive();
    if (node.has("tint")) m.tint = node["tint"].color();
    if (node.has("absorption")) m.absorption = node["absorption"].color();
    return m;
  }
  if (type == "phong") return parse_phong(node);
  if (type == "roughmirror") return parse_rough_mirror(node);
  if (type == "roughglass") {
    node.object({"type", "ior", "alpha", "tint"});
    RoughGlass m;
    if (node.has("ior")) m.ior = node["ior"].positive();
    if (node.has("alpha")) m.alpha = alpha(node["alpha"]);
    if (node.has("tint")) m.tint = node["tint"].color();
    return m;
  }
  node.object({"type", "color"});
  const Color color = node.has("color") ? node["color"].color() : Color(type == "diffuse" ? 0.8f : 1.0f);
  if (type == "diffuse") return Diffuse{color};
  return Emissive{color};
}

OutJson material_json(const Material& material, std::uint32_t id, const WriteContext& context) {
  OutJson j{{"type", material_kind(material)}};
  if (auto* m = std::get_if<Mirror>(&material)) j["tint"] = out(m->tint);
  if (auto* m = std::get_if<Glass>(&material))
    j["ior"] = m->ior, j["tint"] = out(m->tint), j["absorption"] = out(m->absorption);
  if (auto* m = std::get_if<Diffuse>(&material)) j["color"] = out(m->color);
  if (auto* m = std::get_if<Emissive>(&material)) j["color"] = out(m->color);
  if (auto* m = std::get_if<RoughMirror>(&material)) {
    j["alpha"] = m->alpha, j["tint"] = out(m->tint);
    if (m->conductor_fresnel) j["eta"] = out(m->eta), j["k"] = out(m->k);
  }
  if (auto* m = std::get_if<RoughGlass>(&material)) j["ior"] = m->ior, j["alpha"] = m->alpha, j["tint"] = out(m->tint);
  if (auto* m = std::get_if<Phong>(&material)) {
    j["color"] = out(m->color), j["specular"] = out(m->specular), j["shininess"] = m->shininess;
    if (m->texture) j["texture"] = texture_json(*m->texture, id, context);
    j["mapping"] = surface_mapping_name(m->mapping), j["texenv"] = tex_env_name(m->texenv);
    j["blend_color"] = out(m->blend_color), j["texgen"] = tex_gen_name(m->texgen);
  }
  return j;
}

}  // namespace envmap::scene_file
