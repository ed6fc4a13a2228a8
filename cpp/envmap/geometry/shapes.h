#pragma once
/// Procedural meshes in object space (y up, counter-clockwise winding seen from outside, unit
/// per-vertex normals and uvs always filled). Place them with transformed() and core/transform.h.
/// The Utah teapot is in teapot.h. Segment counts below the stated minimum throw InvalidArgument.

#include "envmap/core/types.h"
#include "envmap/geometry/mesh.h"

namespace envmap {

/// A latitude-longitude sphere centred at the origin, poles on ±y. `segments` >= 3 around y,
/// `rings` >= 2 from pole to pole. Smooth (exact sphere) normals. The point at polar angle θ
/// (from +y) and azimuth φ is r (sin θ sin φ, cos θ, sin θ cos φ) with uv = (φ / 2π, 1 − θ / π):
/// u runs from +z toward +x, v = 1 at the top; the u = 0/1 seam and the poles have duplicated
/// vertices so uvs do not wrap across a triangle.
Mesh make_uv_sphere(float radius = 1.0f, int segments = 64, int rings = 32);

/// A torus around the y axis, centred at the origin: the tube of radius `minor_radius` follows
/// the circle of radius `major_radius` in the xz plane (0 < minor < major). Point at major angle φ
/// and minor angle ψ: ((R + r cos ψ) sin φ, r sin ψ, (R + r cos ψ) cos φ), uv = (φ / 2π, ψ / 2π).
/// `major_segments` >= 3, `minor_segments` >= 3. Smooth normals.
Mesh make_torus(float major_radius = 1.0f, float minor_radius = 0.25f, int major_segments = 64,
                int minor_segments = 32);

/// The axis-aligned box [min, max] (min < max on every axis): 24 vertices, 12 triangles, hard
/// per-face outward normals, each face's uvs spanning [0, 1]².
Mesh make_box(const Vec3& min = Vec3(-1.0f), const Vec3& max = Vec3(1.0f));

/// A finite rectangle centred at `center` facing `normal` (any non-zero length), of `size`
/// (width along the tangent t, height along the bitangent b), split into divisions x divisions
/// quads (divisions >= 1; more vertices help per-vertex lighting). t is the unit projection of
/// +x onto the plane, or of −z if `normal` is within ~25° of ±x; b = n × t, so (t, b, n) is
/// right-handed (for a floor with normal +y: t = +x, b = −z). uv = (0, 0) at center − t·w/2 − b·h/2,
/// u along t, v along b. The front face (CCW) is the side `normal` points to.
Mesh make_plane(const Vec3& center = Vec3(0.0f), const Vec3& normal = Vec3(0.0f, 1.0f, 0.0f),
                const Vec2& size = Vec2(2.0f), int divisions = 1);

}  // namespace envmap
