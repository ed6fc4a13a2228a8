// A scene file's "probe": parse and write (parts.h), and the public declaration text functions
// of scene_file.h.
#include <filesystem>
#include <string>

#include "envmap/probe/capture.h"
#include "envmap/scene_file/parts.h"
#include "envmap/scene_file/scene_file.h"

namespace envmap {
namespace scene_file {

namespace {
}  // namespace

ProbeDeclaration parse_probe(const Node& node) {
  node.object({"at", "size", "parallax", "proxy", "exclude_objects", "max_depth", "filter", "spp"}, {"at"});
  ProbeDeclaration d;
  d.at = node["at"].vec3();
  if (node.has("size")) d.size = node["size"].integer(1, kMaxCaptureSize);
  if (node.has("parallax")) d.parallax = node["parallax"].choice(kParallaxNames);
  if (node.has("exclude_objects")) d.exclude_objects = node["exclude_objects"].boolean();
  if (node.has("max_depth")) d.max_depth = node["max_depth"].integer(1, kMaxRaytraceDepth);
  if (node.has("filter")) d.filter = node["filter"].choice(kFilterNames);
  if (node.has("spp")) d.spp = node["spp"].integer(1, 4096);
  if (d.parallax == Parallax::None) {
    if (node.has("proxy")) node["proxy"].fail("unexpected field \"proxy\": parallax \"none\" has no proxy");
    return d;
  }
  const std::string kind = parallax_name(d.parallax);
  const Node proxy = node["proxy"];
  proxy.object({kind}, {kind});
  const Node shape = proxy[kind];
  if (d.parallax == Parallax::Box) {
    if (shape.array() != 2) shape.expected("[[x0, y0, z0], [x1, y1, z1]]");
    d.box = {shape[0].vec3(), shape[1].vec3()};
    if (!(d.box.min.x < d.box.max.x && d.box.min.y < d.box.max.y && d.box.min.z < d.box.max.z))
      shape[1].expected("a corner above the first on every axis");
  } else {
    shape.object({"center", "radius"}, {"center", "radius"});
    d.sphere = {shape["center"].vec3(), shape["radius"].positive()};
  }
  return d;
}

OutJson probe_json(const ProbeDeclaration& d) {
  OutJson j{{"at", out(d.at)}, {"size", d.size}, {"parallax", parallax_name(d.parallax)}};
  if (d.parallax == Parallax::Box) j["proxy"] = {{"box", {out(d.box.min), out(d.box.max)}}};
  if (d.parallax == Parallax::Sphere)
    j["proxy"] = {{"sphere", {{"center", out(d.sphere.center)}, {"radius", d.sphere.radius}}}};
  j["exclude_objects"] = d.exclude_objects, j["max_depth"] = d.max_depth;
  j["filter"] = filter_name(d.filter), j["spp"] = d.spp;
  return j;
}

std::string capture_scene_text(const Scene& scene, bool exclude_objects) {
  const WriteContext context{std::filesystem::path("/"), ""};
  OutJson objects = OutJson::array();
  for (const SceneObject& object : scene.objects()) {
    if (!exclude_objects || object.role != Role::Object) objects.push_back(object_json(object, context));
  }
  return OutJson{{"light", light_json(scene.light())}, {"objects", objects}}.dump();
}

}  // namespace scene_file

ProbeDeclaration parse_probe_declaration(const std::string& text, const std::string& name) {
  scene_file::Json root;
  try {
    root = scene_file::Json::parse(text);
  } catch (const scene_file::Json::parse_error& e) {
    throw InvalidArgument(concat(name, ": not valid JSON: ", e.what()));
  }
  const scene_file::Context context{name, std::filesystem::path(".")};
  return scene_file::parse_probe(scene_file::Node(root, "/probe", context));
}

std::string probe_declaration_json(const ProbeDeclaration& declaration) {
  return scene_file::probe_json(declaration).dump();
}

}  // namespace envmap
