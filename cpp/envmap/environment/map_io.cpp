#include "envmap/environment/map_io.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/float_buffer.h"
#include "envmap/core/memory_budget.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/flat_map.h"
#include "envmap/image/image_io.h"

namespace envmap {
namespace {

constexpr const char* kFacePattern = "{face}";

struct Cell {
  int col, row;
  bool rotate180;
};

// Where each face (in face order) sits in a layout, in units of N.
std::array<Cell, 6> cells(FileLayout layout, CubeConvention convention) {
  if (convention == CubeConvention::Py360convert) {
    if (layout == FileLayout::Cross)  // dice
      return {{{0, 1, false}, {2, 1, false}, {1, 0, false}, {1, 2, false}, {1, 1, false}, {3, 1, false}}};
    if (layout == FileLayout::Strip)  // horizon: F R B L U D
      return {{{3, 0, false}, {1, 0, false}, {4, 0, false}, {5, 0, false}, {0, 0, false}, {2, 0, false}}};
    throw InvalidArgument(concat("the py360convert convention has no '", kFileLayoutNames.name(layout),
                                 "' layout; it writes cross (dice), strip (horizon) or faces"));
  }
  switch (layout) {
    case FileLayout::Cross:
      return {{{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {1, 1, false}, {3, 1, false}}};
    case FileLayout::VCross:
      return {{{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {1, 1, false}, {1, 3, true}}};
    default:
      return {{{0, 0, false}, {1, 0, false}, {2, 0, false}, {3, 0, false}, {4, 0, false}, {5, 0, false}}};
  }
}

IVec2 grid(FileLayout layout) {
  switch (layout) {
    case FileLayout::Cross:
      return {4, 3};
    case FileLayout::VCross:
      return {3, 4};
    default:
      return {6, 1};
  }
}

// Face texel (i, j) <-> placed texel: mirror flips columns, rotate180 flips both; each is its own
// inverse and they commute, so one function serves reading and writing.
void copy_face(const float* src, std::size_t src_stride, float* dst, std::size_t dst_stride, int n,
               int channels, bool flip_columns, bool flip_rows) {
  const std::size_t c = std::size_t(channels);
  for (int j = 0; j < n; ++j) {
    const int sj = flip_rows ? n - 1 - j : j;
    for (int i = 0; i < n; ++i) {
      const int si = flip_columns ? n - 1 - i : i;
      const float* s = src + std::size_t(sj) * src_stride + std::size_t(si) * c;
      std::copy(s, s + c, dst + std::size_t(j) * dst_stride + std::size_t(i) * c);
    }
  }
}

Image mirrored(const Image& face) {
  Image flipped(face.width(), face.height(), face.channels());
  const std::size_t stride = std::size_t(face.width()) * std::size_t(face.channels());
  copy_face(face.data(), stride, flipped.data(), stride, face.width(), face.channels(), true, false);
  return flipped;
}

std::string with_face(const std::string& pattern, int face) {
  std::string path = pattern;
  const std::size_t at = path.find(kFacePattern);
  path.replace(at, std::string(kFacePattern).size(), kCubeFaceTags[face]);
  return path;
}

// The kind of map a file layout holds, and the file layout of a map kind other than cube.
Layout map_kind_of(FileLayout layout) {
  switch (layout) {
    case FileLayout::LatLong:
      return Layout::LatLong;
    case FileLayout::Sphere:
      return Layout::Sphere;
    case FileLayout::Angular:
      return Layout::Angular;
    case FileLayout::Fisheye:
      return Layout::Fisheye;
    case FileLayout::DualFisheye:
      return Layout::DualFisheye;
    default:
      return Layout::Cube;
  }
}

FileLayout flat_file_layout(Layout kind) {
  switch (kind) {
    case Layout::Sphere:
      return FileLayout::Sphere;
    case Layout::Angular:
      return FileLayout::Angular;
    case Layout::Fisheye:
      return FileLayout::Fisheye;
    case Layout::DualFisheye:
      return FileLayout::DualFisheye;
    default:
      return FileLayout::LatLong;
  }
}

bool has_face_pattern(const std::string& path) { return path.find(kFacePattern) != std::string::npos; }

std::string shape_of(const Image& image) { return concat(image.width(), "x", image.height()); }

// Map constructors name the problem but not the file; prefix it.
template <typename Make>
auto naming_file(const std::string& path, Make&& make) {
  try {
    return make();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(concat(path, ": ", e.what()));
  }
}

std::shared_ptr<CubeMap> load_faces(const std::string& pattern, bool mirror) {
  std::array<Image, 6> faces;
  std::array<std::string, 6> paths;
  for (int f = 0; f < 6; ++f) {
    paths[std::size_t(f)] = with_face(pattern, f);
    faces[std::size_t(f)] = read_image(paths[std::size_t(f)]);
    const Image& face = faces[std::size_t(f)];
    const Image& first = faces[0];
    if (face.width() != face.height() || face.width() != first.width() ||
        face.channels() != first.channels()) {
      throw InvalidArgument(concat("cube faces must be square and of equal size and channel count: ",
                                   paths[std::size_t(f)], " is ", shape_of(face), "x", face.channels(),
                                   " but ", paths[0], " is ", shape_of(first), "x", first.channels()));
    }
  }
  if (mirror)
    for (Image& face : faces) face = mirrored(face);
  return naming_file(paths[0], [&] { return std::make_shared<CubeMap>(faces); });
}

}  // namespace

FileLayout parse_file_layout(const std::string& name) { return kFileLayoutNames.parse(name); }

const char* file_layout_name(FileLayout layout) { return kFileLayoutNames.name(layout); }

FileLayout detect_layout(int width, int height, const std::string& what) {
  if (width >= 2 && height >= 1) {
    if (width == 2 * height) return FileLayout::LatLong;
    if (width % 4 == 0 && height % 3 == 0 && width / 4 == height / 3) return FileLayout::Cross;
    if (width % 3 == 0 && height % 4 == 0 && width / 3 == height / 4) return FileLayout::VCross;
    if (width == 6 * height) return FileLayout::Strip;
  }
  throw InvalidArgument(
      concat(what.empty() ? std::string() : what + ": ", "cannot tell the environment-map layout of a ",
             width, "x", height,
             " image; accepted: lat-long 2:1 (W = 2H), horizontal cross 4:3 (4N x 3N), vertical "
             "cross 3:4 (3N x 4N), horizontal strip 6:1 (6N x N), six square files through a "
             "'{face}' pattern (posx negx posy negy posz negz), or a square sphere map with "
             "layout 'sphere'"));
}

// The mirror flag a convention implies; py360convert's faces are mirrored already.
bool mirror_of(bool mirror, CubeConvention convention) {
  if (convention == CubeConvention::OpenGL) return mirror;
  if (mirror) throw InvalidArgument("mirror: the py360convert convention mirrors its faces already");
  return true;
}

Image cube_to_image(const CubeMap& cube, FileLayout layout, bool mirror_in, CubeConvention convention) {
  if (layout != FileLayout::Cross && layout != FileLayout::VCross && layout != FileLayout::Strip) {
    throw InvalidArgument(
        concat("cube_to_image: layout must be cross, vcross or strip, got ", file_layout_name(layout)));
  }
  const int n = cube.size(), c = cube.channels();
  const IVec2 g = grid(layout);
  Image image(g.x * n, g.y * n, c, 0.0f);
  const std::size_t face_stride = std::size_t(n) * std::size_t(c),
                    image_stride = std::size_t(image.width()) * std::size_t(c);
  const auto placed = cells(layout, convention);
  const bool mirror = mirror_of(mirror_in, convention);
  for (int f = 0; f < 6; ++f) {
    const Cell& cell = placed[std::size_t(f)];
    const float* src = cube.data() + std::size_t(f) * std::size_t(n) * face_stride;
    copy_face(src, face_stride, image.pixel(cell.col * n, cell.row * n), image_stride, n, c,
              mirror != cell.rotate180, cell.rotate180);
  }
  return image;
}

std::shared_ptr<CubeMap> cube_from_image(const Image& image, FileLayout layout, bool mirror_in,
                                         const std::string& what, CubeConvention convention) {
  if (layout != FileLayout::Cross && layout != FileLayout::VCross && layout != FileLayout::Strip) {
    throw InvalidArgument(
        concat("cube_from_image: layout must be cross, vcross or strip, got ", file_layout_name(layout)));
  }
  const IVec2 g = grid(layout);
  const int n = image.width() / g.x;
  if (n < 1 || image.width() != g.x * n || image.height() != g.y * n) {
    throw InvalidArgument(concat(what.empty() ? std::string() : what + ": ", "a ", file_layout_name(layout),
                                 " must be ", g.x, "N x ", g.y, "N pixels, got ", shape_of(image)));
  }
  const int c = image.channels();
  if (c > kMaxMapChannels) {
    throw InvalidArgument(concat(what.empty() ? std::string() : what + ": ", "environment maps hold 1 to ",
                                 kMaxMapChannels, " channels, got ", c));
  }
  check_allocation(
      6.0 * n * n * c * sizeof(float),
      concat(what.empty() ? std::string() : what + ": ", "a cube map of 6 x ", n, "x", n, "x", c, " floats"));
  FloatBuffer faces(6 * std::size_t(n) * std::size_t(n) * std::size_t(c));  // copy_face fills each face
  const std::size_t face_stride = std::size_t(n) * std::size_t(c),
                    image_stride = std::size_t(image.width()) * std::size_t(c);
  const auto placed = cells(layout, convention);
  const bool mirror = mirror_of(mirror_in, convention);
  for (int f = 0; f < 6; ++f) {
    const Cell& cell = placed[std::size_t(f)];
    copy_face(image.pixel(cell.col * n, cell.row * n), image_stride,
              faces.data() + std::size_t(f) * std::size_t(n) * face_stride, face_stride, n, c,
              mirror != cell.rotate180, cell.rotate180);
  }
  if (what.empty()) return std::make_shared<CubeMap>(n, c, std::move(faces));
  return naming_file(what, [&] { return std::make_shared<CubeMap>(n, c, std::move(faces)); });
}

std::shared_ptr<EnvironmentMap> load_environment(const std::string& path, const std::string& layout_arg,
                                                 bool mirror_in, const Mat3& eye_from_world, float fov_degrees,
                                                 const std::string& convention_name) {
  const CubeConvention convention = kCubeConventionNames.parse(convention_name);
  // Reject unknown names before touching the disk.
  if (layout_arg != "auto" && !kFileLayoutNames.contains(layout_arg)) {
    std::vector<std::string> valid = kFileLayoutNames.names();
    valid.insert(valid.begin(), "auto");
    throw InvalidArgument(unknown_name_message(kFileLayoutNames.what(), layout_arg, valid));
  }
  if (layout_arg == "faces" || (layout_arg == "auto" && has_face_pattern(path))) {
    if (!has_face_pattern(path)) {
      throw InvalidArgument(
          concat(path, ": layout 'faces' needs a path with a '{face}' pattern, e.g. sky_{face}.exr"));
    }
    return load_faces(path, mirror_of(mirror_in, convention));
  }
  Image image = read_image(path);
  const FileLayout layout = layout_arg == "auto" ? detect_layout(image.width(), image.height(), path)
                                                 : parse_file_layout(layout_arg);
  if (fov_degrees != 0.0f && layout != FileLayout::Fisheye && layout != FileLayout::DualFisheye) {
    throw InvalidArgument(concat(path, ": fov applies to the fisheye and dual-fisheye layouts, not '",
                                 file_layout_name(layout), "'"));
  }
  const float fov = fov_degrees != 0.0f                    ? fov_degrees
                    : layout == FileLayout::DualFisheye ? kDefaultDualFisheyeFovDegrees
                                                        : kDefaultFisheyeFovDegrees;
  switch (layout) {
    case FileLayout::LatLong:
      return naming_file(path, [&] { return std::make_shared<LatLongMap>(std::move(image)); });
    case FileLayout::Sphere:
      return naming_file(path, [&] { return std::make_shared<SphereMap>(std::move(image), eye_from_world); });
    case FileLayout::Angular:
      return naming_file(path, [&] { return std::make_shared<AngularMap>(std::move(image)); });
    case FileLayout::Fisheye:
      return naming_file(path, [&] { return std::make_shared<FisheyeMap>(std::move(image), fov * kPi / 180.0f); });
    case FileLayout::DualFisheye:
      return naming_file(path,
                         [&] { return std::make_shared<DualFisheyeMap>(std::move(image), fov * kPi / 180.0f); });
    default:
      return cube_from_image(image, layout, mirror_in, path, convention);
  }
}

void save_environment(const EnvironmentMap& map, const std::string& path, const std::string& layout_arg,
                      bool mirror_in, const std::string& convention_name) {
  const CubeConvention convention = kCubeConventionNames.parse(convention_name);
  FileLayout layout;
  if (layout_arg.empty()) {
    layout = map.layout() == Layout::Cube ? (has_face_pattern(path) ? FileLayout::Faces : FileLayout::Cross)
                                          : flat_file_layout(map.layout());
  } else {
    layout = parse_file_layout(layout_arg);
  }
  if (map.rotated() || map.scaled()) {
    throw InvalidArgument(concat(path, ": cannot save a map whose to_world or scale is set (the file would "
                                 "lose them): convert it first, which bakes them into the texels"));
  }
  const Layout needed = map_kind_of(layout);
  if (map.layout() != needed) {
    throw InvalidArgument(concat("cannot save a ", layout_name(map.layout()), " map as layout '",
                                 file_layout_name(layout), "': convert it to ", layout_name(needed),
                                 " first"));
  }
  switch (layout) {
    case FileLayout::LatLong:
      write_image(path, static_cast<const LatLongMap&>(map).image());
      return;
    case FileLayout::Sphere:
    case FileLayout::Angular:
    case FileLayout::Fisheye:
    case FileLayout::DualFisheye:
      write_image(path, static_cast<const FlatMap&>(map).image());
      return;
    case FileLayout::Faces: {
      if (!has_face_pattern(path)) {
        throw InvalidArgument(
            concat(path, ": layout 'faces' needs a path with a '{face}' pattern, e.g. sky_{face}.exr"));
      }
      const auto& cube = static_cast<const CubeMap&>(map);
      const bool mirror = mirror_of(mirror_in, convention);
      for (int f = 0; f < 6; ++f) {
        const Image face = cube.face_image(f);
        write_image(with_face(path, f), mirror ? mirrored(face) : face);
      }
      return;
    }
    default:
      write_image(path, cube_to_image(static_cast<const CubeMap&>(map), layout, mirror_in, convention));
  }
}

}  // namespace envmap
