// Camera, light and render options: parse and write (parts.h).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "envmap/scene_file/parts.h"

namespace envmap::scene_file {

Camera parse_camera(const Node& node) {
  node.object({"eye", "target", "up", "fov_y", "width", "height"}, {"eye", "target"});
  const Vec3 eye = node["eye"].vec3(), target = node["target"].vec3();
  const Vec3 up = node.has("up") ? node["up"].vec3() : Vec3(0.0f, 1.0f, 0.0f);
  const float fov_y =
      node.has("fov_y") ? float(node["fov_y"].number(0.0, 180.0, true, "a number in (0, 180)")) : 45.0f;
  const int width = node.has("width") ? node["width"].integer(1, 65536) : 512;
  const int height = node.has("height") ? node["height"].integer(1, 65536) : 512;
  return node.checked([&] { return Camera::look_at(eye, target, up, fov_y, width, height); });
}

OutJson camera_json(const Camera& camera) {
  return {{"eye", out(camera.eye())},
          {"target", out(camera.target())},
          {"up", out(camera.up())},
          {"fov_y", camera.fov_y_degrees()},
          {"width", camera.width()},
          {"height", camera.height()}};
}

Light parse_light(const Node& node) {
  node.object({"position", "ambient", "diffuse", "specular"});
  Light light;
  if (node.has("position")) light.position = node["position"].vec3();
  if (node.has("ambient")) light.ambient = node["ambient"].color();
  if (node.has("diffuse")) light.diffuse = node["diffuse"].color();
  if (node.has("specular")) light.specular = node["specular"].color();
  return light;
}

OutJson light_json(const Light& light) {
  return {{"position", out(light.position)},
          {"ambient", out(light.ambient)},
          {"diffuse", out(light.diffuse)},
          {"specular", out(light.specular)}};
}

RenderOptions parse_options(const Node& node) {
  node.object({"mode", "filter", "spp", "threads", "max_depth", "aovs", "fresnel", "seed", "environment_at_infinity"});
  RenderOptions options;
  if (node.has("mode")) options.mode = node["mode"].choice(kModeNames);
  if (node.has("filter")) options.filter = node["filter"].choice(kFilterNames);
  if (node.has("spp")) options.spp = node["spp"].integer(1, 4096);
  if (node.has("threads")) options.threads = node["threads"].integer(0, 1024);
  if (node.has("max_depth")) options.max_depth = node["max_depth"].integer(1, kMaxRaytraceDepth);
  if (node.has("fresnel")) options.fresnel = node["fresnel"].choice(kFresnelModeNames);
  if (node.has("seed")) options.seed = std::uint32_t(node["seed"].integer(0, std::numeric_limits<int>::max()));
  if (node.has("environment_at_infinity")) options.environment_at_infinity = node["environment_at_infinity"].boolean();
  if (node.has("aovs")) {
    const Node aovs = node["aovs"];
    const std::size_t count = aovs.array(0, "an array of AOV names");
    for (std::size_t k = 0; k < count; ++k) options.aovs.add(aovs[k].choice(kAovNames));
  }
  node.checked([&] {
    validate(options);
    return 0;
  });
  return options;
}

OutJson options_json(const RenderOptions& options) {
  OutJson aovs = OutJson::array();
  for (int k = 0; k < kAovCount; ++k) {
    if (options.aovs.contains(Aov(k))) aovs.push_back(aov_name(Aov(k)));
  }
  OutJson json = {{"mode", mode_name(options.mode)},
                  {"filter", filter_name(options.filter)},
                  {"spp", options.spp},
                  {"threads", options.threads},
                  {"max_depth", options.max_depth},
                  {"aovs", aovs},
                  {"fresnel", kFresnelModeNames.name(options.fresnel)},
                  {"seed", options.seed}};
  // Written only when set, so files of scenes without it are unchanged.
  if (options.environment_at_infinity) json["environment_at_infinity"] = true;
  return json;
}

}  // namespace envmap::scene_file
