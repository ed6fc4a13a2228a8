#pragma once
/// A validated triangle mesh in its own (object) space. Counter-clockwise winding seen from
/// outside: the geometric normal (p1 - p0) x (p2 - p0) points out of closed meshes.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "envmap/core/types.h"

namespace envmap {

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<IVec3> triangles;  ///< vertex indices, CCW from outside
  std::vector<Vec3> normals;     ///< per vertex, unit; empty = compute with compute_vertex_normals
  std::vector<Vec2> uvs;         ///< per vertex texture coordinates; may be empty

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

/// Throws InvalidArgument (naming `what`, the offending index and value) unless the mesh has at
/// least one triangle of non-zero area, indices in range, finite positions, and normals/uvs empty
/// or one per vertex. Zero-area triangles beside others, non-manifold edges and duplicate
/// triangles are accepted (rays simply never hit a zero-area triangle).
void validate(const Mesh& mesh, const char* what = "mesh");

/// Area-weighted vertex normals from the triangles (smooth shading), unit length; a vertex no
/// triangle (of non-zero area) uses gets +y.
std::vector<Vec3> compute_vertex_normals(const Mesh& mesh);

/// Default crease angle (degrees) of with_crease_normals: smooth across gentler bends, split at
/// sharper ones (a cube's edges, a cone's rim).
constexpr float kDefaultCreaseAngle = 60.0f;

/// The mesh with crease-angle vertex normals, for meshes given without normals: each corner of a
/// triangle t gets the area-weighted sum of the face normals of the triangles around its vertex
/// whose face normal is within `crease_angle_degrees` of t's (so t itself always counts); corners
/// of one vertex with equal normals share a vertex, the others get copies of it (position and
/// uv). 0 gives flat facets; 180 or more gives compute_vertex_normals's smooth normals on the
/// same vertices. A zero-area triangle's corners take the vertex's smooth normal. Throws
/// InvalidArgument for a negative or non-finite angle.
Mesh with_crease_normals(const Mesh& mesh, float crease_angle_degrees = kDefaultCreaseAngle);

/// Removes vertices that no triangle references (renumbering the triangles; normals and uvs follow).
void remove_unused_vertices(Mesh& mesh);

/// The mesh with positions transformed by `world_from_object` and normals by its inverse transpose.
/// A mirroring transform (negative determinant) also reverses the winding, so it stays CCW from
/// outside. Throws InvalidArgument if the mesh has normals and the transform is singular.
Mesh transformed(const Mesh& mesh, const Mat4& world_from_object);

}  // namespace envmap
