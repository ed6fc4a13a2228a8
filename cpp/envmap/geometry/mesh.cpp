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

Mesh with_crease_normals(const Mesh& mesh, float crease_angle_degrees) {
  if (!(crease_angle_degrees >= 0.0f) || !std::isfinite(crease_angle_degrees)) {
    throw InvalidArgument(concat("crease_angle: expected a finite angle >= 0 degrees, got ", crease_angle_degrees));
  }
  const std::size_t vertices = mesh.positions.size();
  // Face normals as unnormalised cross products (length 2 * area, so sums weight by area).
  std::vector<DVec3> face(mesh.triangles.size()), unit(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const IVec3& tri = mesh.triangles[t];
    const DVec3 p0(mesh.positions[tri.x]), p1(mesh.positions[tri.y]), p2(mesh.positions[tri.z]);
    face[t] = glm::cross(p1 - p0, p2 - p0);
    const double len = glm::length(face[t]);
    unit[t] = len > 0.0 ? face[t] / len : DVec3(0.0);
  }
  // The triangles around each vertex, in triangle order (so a full sum adds in the same order
  // as compute_vertex_normals and gives the same bits).
  std::vector<std::size_t> start(vertices + 1, 0);
  for (const IVec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[std::size_t(tri[k]) + 1];
  for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  std::vector<std::size_t> around(start.back()), fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) around[fill[std::size_t(mesh.triangles[t][k])]++] = t;

  const double cos_crease = crease_angle_degrees >= 180.0f ? -2.0 : std::cos(glm::radians(double(crease_angle_degrees)));
  auto corner_normal = [&](std::size_t t, std::size_t v) {
    const bool degenerate = unit[t] == DVec3(0.0);
    DVec3 sum(0.0);
    for (std::size_t k = start[v]; k < start[v + 1]; ++k) {
      const std::size_t other = around[k];
      if (degenerate || other == t || glm::dot(unit[t], unit[other]) >= cos_crease) sum += face[other];
    }
    const double len = glm::length(sum);
    return len > 0.0 ? Vec3(sum / len) : Vec3(0.0f, 1.0f, 0.0f);
  };

  Mesh out;
  out.positions = mesh.positions;
  out.uvs = mesh.uvs;
  out.normals.assign(vertices, Vec3(0.0f));
  out.triangles = mesh.triangles;
  std::vector<bool> claimed(vertices, false);
  // Copies of vertex v made so far (new index), for corners whose normal differs from v's.
  std::vector<std::vector<int>> copies(vertices);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = std::size_t(mesh.triangles[t][k]);
      const Vec3 n = corner_normal(t, v);
      if (!claimed[v]) {
        claimed[v] = true;
        out.normals[v] = n;
        continue;
      }
      if (out.normals[v] == n) continue;
      int index = -1;
      for (int c : copies[v])
        if (out.normals[std::size_t(c)] == n) index = c;
      if (index < 0) {
        index = int(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
        out.normals.push_back(n);
        copies[v].push_back(index);
      }
      out.triangles[t][k] = index;
    }
  }
  // A vertex no triangle uses keeps compute_vertex_normals's rule.
  for (std::size_t v = 0; v < vertices; ++v)
    if (!claimed[v]) out.normals[v] = Vec3(0.0f, 1.0f, 0.0f);
  return out;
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
