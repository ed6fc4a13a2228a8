#include "envmap/geometry/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {
namespace {

// One assimp mesh (triangles only, after aiProcess_SortByPType) as an envmap Mesh.
Mesh convert(const aiMesh& in) {
  Mesh out;
  out.positions.reserve(in.mNumVertices);
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    out.positions.emplace_back(in.mVertices[v].x, in.mVertices[v].y, in.mVertices[v].z);
  }
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices == 3)
      out.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
  }
  if (in.HasTextureCoords(0)) {
    out.uvs.reserve(in.mNumVertices);
    for (unsigned v = 0; v < in.mNumVertices; ++v)
      out.uvs.emplace_back(in.mTextureCoords[0][v].x, in.mTextureCoords[0][v].y);
  }
  // Our own area-weighted normals, not aiProcess_GenSmoothNormals: the same rule as meshes built
  // in code, and the fallback for file normals that are zero or not finite.
  const std::vector<Vec3> computed = compute_vertex_normals(out);
  out.normals = computed;
  if (in.HasNormals()) {
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const Vec3 n(in.mNormals[v].x, in.mNormals[v].y, in.mNormals[v].z);
      const float len = glm::length(n);
      if (len > 0.0f && std::isfinite(len)) out.normals[v] = n / len;
    }
  }
  return out;
}

}  // namespace

Mesh load_mesh(const std::string& path, bool* had_normals) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileNotFound(concat("mesh file not found: '", path, "'"));
  Assimp::Importer importer;
  // PreTransformVertices applies node transforms (glTF scenes) and flattens the hierarchy;
  // SortByPType splits points and lines off so only triangle meshes remain to read.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_SortByPType |
                                                     aiProcess_ValidateDataStructure);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw IoError(concat("cannot read mesh file '", path, "': ", importer.GetErrorString()));
  }
  Mesh mesh;
  bool all_have_uvs = true, all_have_normals = true;
  std::vector<Mesh> parts;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    if (!(in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || in.mNumFaces == 0) continue;
    Mesh part = convert(in);
    if (part.triangles.empty()) continue;
    all_have_uvs = all_have_uvs && !part.uvs.empty();
    all_have_normals = all_have_normals && in.HasNormals();
    parts.push_back(std::move(part));
  }
  for (const Mesh& part : parts) {
    const int base = int(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
    mesh.normals.insert(mesh.normals.end(), part.normals.begin(), part.normals.end());
    if (all_have_uvs) mesh.uvs.insert(mesh.uvs.end(), part.uvs.begin(), part.uvs.end());
    for (const IVec3& tri : part.triangles) mesh.triangles.push_back(tri + IVec3(base));
  }
  if (mesh.triangles.empty()) throw InvalidArgument(concat("mesh file '", path, "' contains no triangles"));
  validate(mesh, path.c_str());
  if (had_normals) *had_normals = all_have_normals;
  return mesh;
}

}  // namespace envmap
