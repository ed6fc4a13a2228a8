#pragma once
/// Where an environment map or a texture image was made from: a built-in procedural environment
/// (environment/builtin_environments.h) or an image file. The scene-file reader
/// (scene_file/sources.h) records it on what it makes (EnvironmentMap::source(), Image::source()),
/// so the writer can write that map or image back by reference instead of as pixels.

#include <string>

namespace envmap {

struct ImageSource {
  /// "sky" | "axes"; empty for a file.
  std::string builtin;
  /// Built-ins: the lat-long width in pixels (even, in [8, 16384]; height = width / 2).
  int width = 1024;
  /// Files: the path (absolute, or relative to the process's working directory).
  std::string file;
  /// Environments: for a file, how it is stored: "auto" | "latlong" | "cross" | "vcross" |
  /// "strip" | "faces" | "sphere"; for a built-in, the map it is converted to: "latlong" |
  /// "cube" (faces of width / 4) | "sphere" (seen from +z, width / 2 square).
  /// Textures: "latlong" (the image as is) or "sphere" (a built-in as a sphere map).
  std::string layout = "auto";
  /// Files: the cube faces are authored mirrored (as cmgen's and py360convert's); see map_io.h.
  bool mirror = false;
};

}  // namespace envmap
