#pragma once
/// Reading triangle meshes from files (the only assimp user): OBJ, PLY, STL and glTF 2.0
/// (.gltf with embedded or external buffers, .glb), and whatever else assimp reads.

#include <string>

#include "envmap/geometry/mesh.h"

namespace envmap {

/// Loads every mesh in the file, merged into one Mesh in the file's own coordinates (node
/// transforms of glTF scenes applied). Polygons are triangulated, identical vertices joined.
/// Normals are kept when the file has them and otherwise generated smooth (area-weighted, as
/// compute_vertex_normals); `had_normals` (may be null) says whether every mesh of the file had
/// them (Scene then replaces generated ones by crease-angle normals); uvs (first channel) are kept when present, else left empty. Lines
/// and points are ignored.
/// Throws FileNotFound if `path` does not exist, IoError (with assimp's message) if it cannot be
/// parsed, InvalidArgument if it holds no triangle. The result passes validate().
Mesh load_mesh(const std::string& path, bool* had_normals = nullptr);

}  // namespace envmap
