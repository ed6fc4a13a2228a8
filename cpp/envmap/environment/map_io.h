#pragma once
/// Environment maps in image files (through image_io.h). File layouts:
///   latlong  W x H with W = 2H (any W x H when asked for explicitly)
///   cross    horizontal cross 4N x 3N:      . +Y  .  .
///                                           -X +Z +X -Z
///                                            . -Y  .  .
///   vcross   vertical cross 3N x 4N:        . +Y  .
///                                           -X +Z +X
///                                            . -Y  .
///                                            . -Z  .     (-Z rotated 180 degrees)
///   strip    horizontal strip 6N x N: +X -X +Y -Y +Z -Z left to right
///   faces    six N x N files named by a path with "{face}" -> posx negx posy negy posz negz
///   sphere   an S x S sphere map (only when asked for: a square is not detected)
///   angular  an S x S angular map (light probe), only when asked for
///   fisheye  an S x S equidistant fisheye of field of view `fov` (default 180 degrees), only
///            when asked for
///   dual-fisheye  a 2N x N dual fisheye, each lens of field of view `fov` (default 190
///            degrees), only when asked for (2:1 is detected as lat-long)
/// Faces are placed exactly as stored (OpenGL orientation, row 0 = t = 0), unflipped, so in
/// both crosses every edge between adjacent faces meets its neighbour; in the vertical cross
/// -Z turns 180 degrees so that its bottom row (y = -1) meets -Y's bottom row, as usual.
/// Cells of a cross that hold no face are written as 0 and ignored on reading.
/// `mirror` flips every face left-right (i -> N - 1 - i) after reading / before writing, for
/// faces authored as seen from inside the cube (cmgen, py360convert): OpenGL's faces look
/// mirrored from inside in a right-handed world (mapping.h).

#include <memory>
#include <string>

#include "envmap/core/name_table.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/environment_map.h"

namespace envmap {

enum class FileLayout { LatLong, Cross, VCross, Strip, Faces, Sphere, Angular, Fisheye, DualFisheye };
inline constexpr NameTable<FileLayout, 9> kFileLayoutNames{
    "environment-map layout",
    {{{"latlong", FileLayout::LatLong},
      {"cross", FileLayout::Cross},
      {"vcross", FileLayout::VCross},
      {"strip", FileLayout::Strip},
      {"faces", FileLayout::Faces},
      {"sphere", FileLayout::Sphere},
      {"angular", FileLayout::Angular},
      {"fisheye", FileLayout::Fisheye},
      {"dual-fisheye", FileLayout::DualFisheye}}}};

/// Default full field of view in degrees of the fisheye (180) and dual-fisheye (190) layouts.
constexpr float kDefaultFisheyeFovDegrees = 180.0f;
constexpr float kDefaultDualFisheyeFovDegrees = 190.0f;

/// How a file arranges cube faces. opengl: as above. py360convert: as py360convert's e2c/c2e
/// (measured on a direction-coded map): every face mirrored left-right (seen from inside), its
/// dice cross (layout cross) with the middle row +X +Z -X -Z, +Y above and -Y below +Z, its
/// horizon strip (layout strip) F R B L U D = +Z -X -Z +X +Y -Y; six face files are mirrored.
/// It has no vertical cross.
enum class CubeConvention { OpenGL, Py360convert };
inline constexpr NameTable<CubeConvention, 2> kCubeConventionNames{
    "cube convention", {{{"opengl", CubeConvention::OpenGL}, {"py360convert", CubeConvention::Py360convert}}}};

/// kFileLayoutNames.parse / .name (InvalidArgument in core/name_table.h's style).
FileLayout parse_file_layout(const std::string& name);
const char* file_layout_name(FileLayout layout);

/// The layout an image of width x height holds: latlong (2:1), cross (4:3), vcross (3:4) or
/// strip (6:1), each with integral faces. Throws InvalidArgument naming `what` (a file name;
/// may be empty), the size found and the shapes accepted.
FileLayout detect_layout(int width, int height, const std::string& what = "");

/// Reads an environment map. `layout`: "auto" (a "{face}" pattern -> faces, otherwise by
/// aspect ratio) or one of the file layouts. `eye_from_world` is the view of a sphere map;
/// `fov_degrees` the field of view of a fisheye or dual fisheye (0: the layout's default).
/// Throws FileNotFound / IoError from reading and InvalidArgument naming the file for a shape
/// that does not fit the layout, unequal face sizes, or more than 4 channels.
std::shared_ptr<EnvironmentMap> load_environment(const std::string& path, const std::string& layout = "auto",
                                                 bool mirror = false,
                                                 const Mat3& eye_from_world = Mat3(1.0f),
                                                 float fov_degrees = 0.0f,
                                                 const std::string& convention = "opengl");

/// Writes `map`. `layout` "" chooses latlong / cross (faces if path holds "{face}") / sphere by
/// the map's kind (a flat map as its own kind); a cube layout needs a CubeMap, "latlong" a
/// LatLongMap, "sphere" / "angular" / "fisheye" / "dual-fisheye" a map of that kind (convert
/// first): otherwise InvalidArgument.
/// `convention` (kCubeConventionNames) applies to cube layouts; "py360convert" excludes `mirror`.
void save_environment(const EnvironmentMap& map, const std::string& path, const std::string& layout = "",
                      bool mirror = false, const std::string& convention = "opengl");

/// A cube map assembled into one image of layout cross, vcross or strip, and back.
Image cube_to_image(const CubeMap& cube, FileLayout layout, bool mirror = false,
                    CubeConvention convention = CubeConvention::OpenGL);
std::shared_ptr<CubeMap> cube_from_image(const Image& image, FileLayout layout, bool mirror = false,
                                         const std::string& what = "",
                                         CubeConvention convention = CubeConvention::OpenGL);

}  // namespace envmap
