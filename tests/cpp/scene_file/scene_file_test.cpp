// Scene files: canonical round trips, the GL-stack transform order, and every error class with
// its message (file, JSON pointer, what was expected, the nearest valid name).
#include "envmap/scene_file/scene_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "envmap/core/error.h"
#include "envmap/environment/cube_map.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

namespace fs = std::filesystem;

// A small scene using every object type but mesh_file (which needs a file on disk).
const char* const kScene = R"({
  "camera": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "fov_y": 40, "width": 48, "height": 32},
  "environment": {"builtin": "axes", "width": 64},
  "light": {"position": [3, 4, 5]},
  "objects": [
    {"type": "sphere", "center": [1, 0, 0], "radius": 0.5, "material": {"type": "mirror"},
     "transform": [{"translate": [0, 2, 0]}, {"rotate": [90, 0, 0, 1]}]},
    {"type": "teapot", "level": 2, "material": {"type": "glass", "ior": 1.33, "tint": [1, 0.9, 0.8]},
     "transform": [{"scale": [0.3, 0.3, 0.3]}]},
    {"type": "torus", "major_radius": 1, "minor_radius": 0.2, "material": {"type": "phong", "specular": [1, 1, 1]}},
    {"type": "box", "min": [-3, -1.5, -3], "max": [3, -1, 3], "material": {"type": "diffuse"}, "role": "environment"},
    {"type": "plane", "size": [4, 4], "divisions": 2, "material": {"type": "emissive", "color": [0.5, 0.5, 0.5]}},
    {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [[0, 1, 2]],
     "material": {"type": "mirror", "tint": [0.5, 0.5, 0.5]}}
  ],
  "render": {"mode": "envmap", "filter": "nearest", "spp": 2, "threads": 2, "aovs": ["depth", "normal"]}
})";

std::string save_text(const SceneFile& file) {
  return scene_to_json(file.scene, file.camera, file.options, fs::current_path().string());
}

TEST(SceneFile, CanonicalJsonRoundTripsIdentically) {
  const SceneFile first = parse_scene(kScene, "scene.json", ".");
  const std::string once = save_text(first);
  const SceneFile second = parse_scene(once, "saved.json", ".");
  const std::string twice = save_text(second);
  EXPECT_EQ(once, twice);
  EXPECT_EQ(second.scene.objects().size(), 6u);
  EXPECT_EQ(second.options.spp, 2);
  EXPECT_TRUE(second.options.aovs.contains(Aov::Normal));
  EXPECT_EQ(second.camera.width(), 48);
}

TEST(SceneFile, RoundTripRendersIdentically) {
  const SceneFile first = parse_scene(kScene, "scene.json", ".");
  const SceneFile second = parse_scene(save_text(first), "saved.json", ".");
  const RenderResult a = render(first.scene, first.camera, first.options);
  const RenderResult b = render(second.scene, second.camera, second.options);
  ASSERT_EQ(a.image.size(), b.image.size());
  for (std::size_t k = 0; k < a.image.size(); ++k) {
    ASSERT_EQ(a.image.data()[k], b.image.data()[k]) << "float " << k;
  }
}

TEST(SceneFile, TransformStepsComposeLikeTheGlMatrixStack) {
  // [translate (0,2,0), rotate 90° about z]: the rotation acts first, so the centre (1, 0, 0)
  // goes to (0, 1, 0) and then to (0, 3, 0).
  const SceneFile file = parse_scene(kScene, "scene.json", ".");
  const SceneObject& sphere = file.scene.objects()[0];
  ASSERT_TRUE(sphere.is_sphere);
  EXPECT_NEAR(sphere.center.x, 0.0f, 1e-6f) << "float rounding of cos 90°";
  EXPECT_NEAR(sphere.center.y, 3.0f, 1e-6f);
  EXPECT_NEAR(sphere.center.z, 0.0f, 1e-6f);
  EXPECT_NEAR(sphere.radius, 0.5f, 1e-6f);
}

TEST(SceneFile, BuiltinCubeLayoutMakesACubeMapOfAQuarterTheWidth) {
  const SceneFile file = parse_scene(
      R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
          "environment": {"builtin": "sky", "width": 64, "layout": "cube"}, "objects": []})",
      "cube.json", ".");
  const auto* cube = dynamic_cast<const CubeMap*>(file.scene.environment().get());
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(cube->size(), 16);
}

// Parses `text` and returns the message of the exception of type E it must throw.
template <typename E>
std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "scene.json", ".");
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception for " << text;
  return "";
}

std::string with_object(const std::string& object) {
  return R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "environment": {"builtin": "axes", "width": 8},
             "objects": [{"type": "sphere", "radius": 1, "material": {"type": "mirror"}},
                         {"type": "sphere", "radius": 1, "material": {"type": "mirror"}}, )" +
         object + "]}";
}

TEST(SceneFileErrors, WrongTypeNamesTheJsonPointer) {
  EXPECT_EQ(error_of<InvalidArgument>(with_object(
                R"({"type": "sphere", "radius": 1, "material": {"type": "glass", "ior": "glass"}})")),
            R"(scene.json: /objects/2/material/ior: expected a number > 0, got "glass")");
  EXPECT_EQ(error_of<InvalidArgument>(
                with_object(R"({"type": "sphere", "radius": -1, "material": {"type": "mirror"}})")),
            "scene.json: /objects/2/radius: expected a number > 0, got -1");
  EXPECT_EQ(error_of<InvalidArgument>(
                with_object(R"({"type": "teapot", "level": 2.5, "material": {"type": "mirror"}})")),
            "scene.json: /objects/2/level: expected an integer in [1, 64], got 2.5");
  EXPECT_EQ(error_of<InvalidArgument>(with_object(
                R"({"type": "sphere", "radius": 1, "center": [1, 2], "material": {"type": "mirror"}})")),
            "scene.json: /objects/2/center: expected an array of 3 numbers, got [1,2]");
}

TEST(SceneFileErrors, UnknownFieldSuggestsTheNearestName) {
  const std::string message = error_of<InvalidArgument>(
      with_object(R"({"type": "sphere", "raduis": 1, "material": {"type": "mirror"}})"));
  EXPECT_EQ(
      message.rfind(R"(scene.json: /objects/2/raduis: unknown field "raduis" (did you mean "radius"?); expected one of "type", )", 0),
      0u)
      << message;
  const std::string top = error_of<InvalidArgument>(
      R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "environment": {"builtin": "axes"}, "objets": []})");
  EXPECT_NE(top.find(R"(scene.json: /objets: unknown field "objets" (did you mean "objects"?))"),
            std::string::npos)
      << top;
}

TEST(SceneFileErrors, UnknownNameSuggestsTheNearestOne) {
  EXPECT_EQ(
      error_of<InvalidArgument>(
          with_object(R"({"type": "sphere", "radius": 1, "material": {"type": "mirorr"}})")),
      R"(scene.json: /objects/2/material/type: unknown material type "mirorr" (did you mean "mirror"?); expected one of "mirror", "glass", "phong", "diffuse", "emissive", "roughmirror", "roughglass")");
}

TEST(SceneFileErrors, MissingRequiredField) {
  EXPECT_EQ(error_of<InvalidArgument>(with_object(R"({"type": "sphere", "material": {"type": "mirror"}})")),
            R"(scene.json: /objects/2: missing required field "radius")");
  EXPECT_EQ(error_of<InvalidArgument>(R"({"environment": {"builtin": "axes"}, "objects": []})"),
            R"(scene.json: /: missing required field "camera")");
}

TEST(SceneFileErrors, LibraryValidationIsLabelledWithThePointer) {
  // eye == target is caught by Camera::look_at; the message gains the file and pointer.
  const std::string message = error_of<InvalidArgument>(
      R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}, "environment": {"builtin": "axes"}, "objects": []})");
  EXPECT_EQ(message.rfind("scene.json: /camera: ", 0), 0u) << message;
}

TEST(SceneFileErrors, MissingFilesAreFileNotFound) {
  const std::string message = error_of<FileNotFound>(R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
                                 "environment": {"file": "no_such_map.exr"}, "objects": []})");
  EXPECT_EQ(message.rfind("scene.json: /environment/file: file not found: ", 0), 0u) << message;
  EXPECT_NE(message.find("no_such_map.exr"), std::string::npos) << message;
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), FileNotFound);
}

TEST(SceneFileErrors, InvalidJsonIsAnIoErrorWithTheLine) {
  const std::string message = error_of<IoError>("{\n  \"camera\": {,\n}");
  EXPECT_EQ(message.rfind("scene.json: not valid JSON: parse error at line 2", 0), 0u) << message;
}

TEST(SceneFile, SaveWritesAFileThatLoadsBack) {
  const fs::path dir = fs::temp_directory_path() / "envmap_scene_file_test";
  fs::create_directories(dir);
  const SceneFile first = parse_scene(kScene, "scene.json", ".");
  save_scene((dir / "saved.json").string(), first.scene, first.camera, first.options);
  const SceneFile second = load_scene((dir / "saved.json").string());
  EXPECT_EQ(save_text(first), save_text(second));
  EXPECT_FALSE(fs::exists(dir / "saved.json.tmp"));
  EXPECT_THROW(
      save_scene((dir / "missing_folder" / "x.json").string(), first.scene, first.camera, first.options),
      IoError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace envmap

namespace envmap {
namespace {

TEST(SceneFile, GlassAbsorptionRoundTrips) {
  const SceneFile file = parse_scene(with_object(R"({"type": "sphere", "radius": 1,
      "material": {"type": "glass", "absorption": [0.25, 0.5, 2]}})"),
                                     "scene.json", ".");
  const Glass& glass = std::get<Glass>(file.scene.objects()[2].material);
  EXPECT_EQ(glass.absorption, Color(0.25f, 0.5f, 2.0f));
  const SceneFile again = parse_scene(save_text(file), "saved.json", ".");
  EXPECT_EQ(std::get<Glass>(again.scene.objects()[2].material).absorption, glass.absorption);
  std::string text = save_text(file);
  text.erase(std::remove_if(text.begin(), text.end(), [](char c) { return std::isspace(c); }), text.end());
  EXPECT_NE(text.find(R"("absorption":[0.25,0.5,2.0])"), std::string::npos) << text;
}

TEST(SceneFile, ProbeDeclarationRoundTripsCanonically) {
  const ProbeDeclaration d = parse_probe_declaration(
      R"({"at": [0, 1, 0], "size": 16, "parallax": "sphere", "proxy": {"sphere": {"center": [0, 0, 0], "radius": 4}}})");
  EXPECT_EQ(d.parallax, Parallax::Sphere);
  EXPECT_EQ(d.sphere.radius, 4.0f);
  const std::string text = probe_declaration_json(d);
  EXPECT_EQ(text,
            R"({"at":[0.0,1.0,0.0],"size":16,"parallax":"sphere","proxy":{"sphere":{"center":[0.0,0.0,0.0],)"
            R"("radius":4.0}},"exclude_objects":true,"max_depth":8,"filter":"bilinear","spp":1})");
  EXPECT_EQ(probe_declaration_json(parse_probe_declaration(text)), text);
}

TEST(SceneFileErrors, BadProbeFieldsNameTheirPointer) {
  const auto message = [](const std::string& probe) {
    try {
      parse_probe_declaration(probe, "scene.json");
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"at": [0, 0, 0], "parallax": "box", "proxy": {"box": [[1, 1, 1], [0, 2, 2]]}})"),
            "scene.json: /probe/proxy/box/1: expected a corner above the first on every axis, got [0,2,2]");
  EXPECT_EQ(message(R"({"at": [0, 0, 0], "parallax": "box"})"),
            R"(scene.json: /probe: missing required field "proxy")");
  EXPECT_EQ(message(R"({"at": [0, 0, 0], "size": 0})"),
            "scene.json: /probe/size: expected an integer in [1, 8192], got 0");
}

}  // namespace
}  // namespace envmap

namespace envmap {
namespace {

// The writer writes back by reference what keeps its source, and only that: no registry.
TEST(SceneFile, MadeMapsAndTexturesKeepTheirSource) {
  ImageSource source;
  source.builtin = "sky";
  source.width = 16;
  source.layout = "cube";
  const std::shared_ptr<const EnvironmentMap> map = make_environment(source);
  ASSERT_TRUE(map->source().has_value());
  EXPECT_EQ(map->source()->layout, "cube");
  source.layout = "sphere";
  const std::shared_ptr<const Image> texture = make_texture(source);
  ASSERT_TRUE(texture->source().has_value());
  EXPECT_EQ(texture->source()->layout, "sphere");

  Scene scene(make_constant_environment(Color(1.0f)));
  EXPECT_FALSE(scene.environment()->source().has_value());
  const Camera camera = Camera::look_at(Vec3(0.0f, 0.0f, 3.0f), Vec3(0.0f), Vec3(0.0f, 1.0f, 0.0f), 45.0f, 8, 8);
  EXPECT_THROW(scene_to_json(scene, camera, RenderOptions{}, "."), InvalidArgument);
  scene.set_environment(map);
  const std::string text = scene_to_json(scene, camera, RenderOptions{}, ".");
  EXPECT_NE(text.find(R"("builtin": "sky")"), std::string::npos) << text;
}

}  // namespace
}  // namespace envmap
