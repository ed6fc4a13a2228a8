#include "envmap/geometry/mesh.h"

#include <cmath>
#include <cstddef>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/core/transform.h"

namespace envmap {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

void validate(const Mesh& mesh, const char* what) {
  if (mesh.triangles.empty()) throw InvalidArgument(concat(what, ": mesh has no triangles"));
  const std::size_t n = mesh.positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = mesh.positions[i];
    if (!finite(p)) {
      throw InvalidArgument(
          concat(what, ": vertex ", i, " position is not finite: (", p.x, ", ", p.y, ", ", p.z, ")"));
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const IVec3& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || std::size_t(tri[k]) >= n) {
        throw InvalidArgument(
            concat(what, ": triangle ", t, " vertex index ", tri[k], " out of range [0, ", n, ")"));
      }
    }
  }
  // A mesh of zero-area triangles only has no surface: every ray would miss it, silently.
  bool has_area = false;
  for (const IVec3& tri : mesh.triangles) {
    const Vec3 p0 = mesh.positions[std::size_t(tri.x)];
    const Vec3 c = glm::cross(mesh.positions[std::size_t(tri.y)] - p0, mesh.positions[std::size_t(tri.z)] - p0);
    if (glm::dot(c, c) > 0.0f) {
      has_area = true;
      break;
    }
  }
  if (!has_area) {
    throw InvalidArgument(
        concat(what, ": all ", mesh.triangles.size(), " triangles have zero area (a degenerate mesh has no surface)"));
  }
  if (!mesh.normals.empty() && mesh.normals.size() != n) {
    throw InvalidArgument(concat(what, ": ", mesh.normals.size(), " normals for ", n,
                                 " vertices (expected none or one per vertex)"));
  }
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    if (!finite(mesh.normals[i])) throw InvalidArgument(concat(what, ": normal ", i, " is not finite"));
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) {
    throw InvalidArgument(
        concat(what, ": ", mesh.uvs.size(), " uvs for ", n, " vertices (expected none or one per vertex)"));
  }
}

std::vector<Vec3> compute_vertex_normals(const Mesh& mesh) {
  // The unnormalised cross product has length 2 * area: summing it weights faces by area.
  // Accumulate in double so large meshes do not lose small faces.
  std::vector<DVec3> sum(mesh.positions.size(), DVec3(0.0));
  for (const IVec3& tri : mesh.triangles) {
    const DVec3 p0(mesh.positions[tri.x]), p1(mesh.positions[tri.y]), p2(mesh.positions[tri.z]);
    const DVec3 n = glm::cross(p1 - p0, p2 - p0);
    sum[tri.x] += n, sum[tri.y] += n, sum[tri.z] += n;
  }
  std::vector<Vec3> normals(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    // A vertex used by no (or only zero-area) triangles has no defined normal; +y keeps it unit.
    normals[i] = len > 0.0 ? Vec3(sum[i] / len) : Vec3(0.0f, 1.0f, 0.0f);
  }
  return normals;
}

void remove_unused_vertices(Mesh& mesh) {
  std::vector<int> new_index(mesh.positions.size(), -1);
  for (const IVec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) new_index[tri[k]] = 0;
  int count = 0;
  for (std::size_t v = 0; v < new_index.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = count;
    mesh.positions[count] = mesh.positions[v];
    if (!mesh.normals.empty()) mesh.normals[count] = mesh.normals[v];
    if (!mesh.uvs.empty()) mesh.uvs[count] = mesh.uvs[v];
    ++count;
  }
  mesh.positions.resize(count);
  if (!mesh.normals.empty()) mesh.normals.resize(count);
  if (!mesh.uvs.empty()) mesh.uvs.resize(count);
  for (IVec3& tri : mesh.triangles) tri = IVec3(new_index[tri.x], new_index[tri.y], new_index[tri.z]);
}

Mesh transformed(const Mesh& mesh, const Mat4& world_from_object) {
  const glm::dmat4 m(world_from_object);
  Mesh out;
  out.triangles = mesh.triangles;
  out.uvs = mesh.uvs;
  out.positions.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) out.positions.push_back(Vec3(transform_point(m, DVec3(p))));
  if (!mesh.normals.empty()) {
    const glm::dmat3 nm = normal_matrix(m);
    out.normals.reserve(mesh.normals.size());
    for (const Vec3& n : mesh.normals) out.normals.push_back(Vec3(glm::normalize(nm * DVec3(n))));
  }
  // A mirroring transform (negative determinant) would turn the winding inside out.
  if (glm::determinant(glm::dmat3(m)) < 0.0) {
    for (IVec3& tri : out.triangles) std::swap(tri.y, tri.z);
  }
  return out;
}

}  // namespace envmap
