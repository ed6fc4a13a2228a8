// Environments and textures from built-ins and files, and back (sources.h). A made map or image
// keeps its ImageSource, as Mitsuba's envmap keeps its filename, so no registry is needed to write
// it back by reference.
#include "envmap/scene_file/sources.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/map_io.h"
#include "envmap/environment/flat_map.h"
#include "envmap/image/image_io.h"
#include "envmap/scene_file/scene_file.h"

namespace envmap {
namespace scene_file {
namespace fs = std::filesystem;

namespace {

// A file's layout: "auto" (detected) or one of map_io.h's; a built-in's: the map kinds; a
// texture's: the two flat kinds.
Names file_layouts() {
  Names names = kFileLayoutNames.names();
  names.insert(names.begin(), "auto");
  return names;
}
const Names kFileLayouts = file_layouts();
const Names kBuiltinLayouts{"latlong", "cube", "sphere"};
const Names kTextureLayouts{"latlong", "sphere"};
const Names kBuiltins = kBuiltinEnvironmentNames.names();

// A built-in as the layout asked for (cube faces width / 4 and sphere maps width / 2 keep
// about the lat-long map's texel angle).
std::shared_ptr<EnvironmentMap> builtin_environment_map(const ImageSource& source) {
  auto latlong = std::make_shared<LatLongMap>(builtin_environment(source.builtin, source.width));
  if (source.layout == "cube") return to_cube(*latlong, std::max(1, source.width / 4));
  if (source.layout == "sphere") return to_sphere(*latlong, std::max(1, source.width / 2));
  return latlong;
}

// A built-in as a texture image: lat-long as is, or its sphere map (for texgen sphere).
Image builtin_texture(const ImageSource& source) {
  Image latlong = builtin_environment(source.builtin, source.width);
  if (source.layout != "sphere") return latlong;
  return to_sphere(LatLongMap(std::move(latlong)), std::max(1, source.width / 2))->image();
}

// Writes a map that has no description beside the scene file: lat-long and cube maps as they
// are (latlong, cross); a sphere map, whose view a file cannot record, as a lat-long map.
ImageSource write_side_environment(const EnvironmentMap& map, const std::string& path) {
  ImageSource source;
  source.file = path;
  source.layout = map.layout() == Layout::Cube ? "cross" : "latlong";
  if (map.rotated() || map.scaled()) {
    // The side file holds the texels as they are; the JSON beside it holds to_world and scale.
    return write_side_environment(*map.with_transform(Mat3(1.0f), 1.0f), path);
  }
  if (map.layout() == Layout::Sphere) {
    const int size = int(std::lround(4.0f / map.texel_angle()));  // texel_angle() = 4 / S
    save_environment(*to_latlong(map, 2 * std::max(1, size)), path, "latlong");
  } else if (map.layout() != Layout::Cube && map.layout() != Layout::LatLong) {
    // Angular and fisheye maps: a lat-long map of about their texel angle.
    const int half = int(std::lround(kPi / map.texel_angle()));
    save_environment(*to_latlong(map, 2 * std::max(1, half)), path, "latlong");
  } else {
    save_environment(map, path, source.layout);
  }
  return source;
}

// For callers other than the parser (which checks each field with its pointer).
void check_source(const ImageSource& source, bool texture) {
  const bool builtin = !source.builtin.empty();
  const Names& layouts =
      builtin ? (texture ? kTextureLayouts : kBuiltinLayouts) : (texture ? kTextureLayouts : kFileLayouts);
  if (builtin == !source.file.empty())
    throw InvalidArgument("an image source names exactly one of builtin and file");
  if (builtin && !contains(kBuiltins, source.builtin)) {
    throw InvalidArgument(unknown_name_message(kBuiltinEnvironmentNames.what(), source.builtin, kBuiltins));
  }
  if (!contains(layouts, source.layout)) {
    throw InvalidArgument(unknown_name_message("layout", source.layout, layouts));
  }
}

}  // namespace

ImageSource parse_image_source(const Node& node, bool texture) {
  ImageSource source;
  if (!node.json().is_object()) node.expected("an object with \"builtin\" or \"file\"");
  if (node.has("builtin")) {
    node.object(texture ? Names{"builtin", "width", "layout"}
                        : Names{"builtin", "width", "layout", "to_world", "scale"},
                {"builtin"});
    source.builtin = node["builtin"].name(kBuiltins, kBuiltinEnvironmentNames.what());
    if (node.has("width")) {
      source.width = node["width"].integer(8, 16384);
      if (source.width % 2) node["width"].expected("an even width (the height is width / 2)");
    }
    source.layout =
        node.has("layout") ? node["layout"].name(texture ? kTextureLayouts : kBuiltinLayouts, "layout") : "latlong";
  } else if (node.has("file")) {
    if (texture) {
      node.object({"file"}, {"file"});
      source.layout = "latlong";
    } else {
      node.object({"file", "layout", "mirror", "to_world", "scale"}, {"file"});
      source.layout = node.has("layout") ? node["layout"].name(kFileLayouts, kFileLayoutNames.what()) : "auto";
      source.mirror = node.has("mirror") && node["mirror"].boolean();
    }
    // A "{face}" pattern names six files, which the loader checks itself.
    source.file =
        node["file"].string().find("{face}") != std::string::npos
            ? (node.context().base_dir / fs::path(node["file"].string())).lexically_normal().string()
            : node["file"].existing_file();
  } else {
    node.object({"builtin", "file"}, {"file"});
  }
  return source;
}

OutJson image_source_json(const ImageSource& s, bool texture, const WriteContext& context) {
  if (!s.builtin.empty()) return OutJson{{"builtin", s.builtin}, {"width", s.width}, {"layout", s.layout}};
  if (texture) return OutJson{{"file", context.relative(s.file)}};
  return OutJson{{"file", context.relative(s.file)}, {"layout", s.layout}, {"mirror", s.mirror}};
}

std::shared_ptr<const EnvironmentMap> parse_environment(const Node& node) {
  const ImageSource source = parse_image_source(node, false);
  Mat3 to_world(1.0f);
  float scale = 1.0f;
  if (node.has("to_world")) {
    const Node field = node["to_world"];
    const Mat4 m = parse_transform(field);
    if (m[3] != Vec4(0.0f, 0.0f, 0.0f, 1.0f))
      field.fail("expected rotations only: an environment is at infinity and cannot be translated");
    to_world = Mat3(m);
    field.checked([&] {
      check_rotation(to_world, "rotations only (no scale, shear or mirror)");
      return 0;
    });
  }
  if (node.has("scale"))
    scale = float(node["scale"].number(0.0, std::numeric_limits<float>::max(), false, "a finite number >= 0"));
  std::shared_ptr<const EnvironmentMap> map = node.checked([&] { return make_environment(source); });
  if (to_world == Mat3(1.0f) && scale == 1.0f) return map;
  return node.checked([&] { return map->with_transform(to_world, scale); });
}

OutJson environment_json(const EnvironmentMap& map, const WriteContext& context) {
  OutJson out;
  if (map.source()) {
    out = image_source_json(*map.source(), false, context);
  } else {
    const std::string path = context.side_file("environment", "the environment map");
    out = image_source_json(write_side_environment(map, path), false, context);
  }
  if (map.rotated()) out["to_world"] = transform_json(Mat4(map.to_world()));
  if (map.scaled()) out["scale"] = map.scale();
  return out;
}

OutJson texture_json(const Image& image, std::uint32_t id, const WriteContext& context) {
  if (image.source()) return image_source_json(*image.source(), true, context);
  ImageSource s;
  s.file = context.side_file(concat("texture", id), concat("the texture of object ", id));
  write_image(s.file, image);
  return image_source_json(s, true, context);
}

}  // namespace scene_file

std::shared_ptr<const EnvironmentMap> make_environment(const ImageSource& source) {
  scene_file::check_source(source, false);
  std::shared_ptr<EnvironmentMap> map = source.builtin.empty()
                                            ? load_environment(source.file, source.layout, source.mirror)
                                            : scene_file::builtin_environment_map(source);
  map->set_source(source);
  return map;
}

std::shared_ptr<const Image> make_texture(const ImageSource& source) {
  scene_file::check_source(source, true);
  auto image = std::make_shared<Image>(source.builtin.empty() ? read_image(source.file)
                                                              : scene_file::builtin_texture(source));
  image->set_source(source);
  return image;
}

}  // namespace envmap
