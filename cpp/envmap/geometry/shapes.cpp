#include "envmap/geometry/shapes.h"

#include <cmath>

#include "envmap/core/error.h"

namespace envmap {
namespace {

void require(bool ok, const char* what, const char* name, double value, const char* expected) {
  if (!ok) throw InvalidArgument(concat(what, ": ", name, " must be ", expected, ", got ", value));
}

// Grid of (nu + 1) x (nv + 1) vertices, vertex (i, j) at index i * (nv + 1) + j. Each cell gives
// the triangles (a, b, c) and (a, c, d) with a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1):
// counter-clockwise around ∂/∂i × ∂/∂j. Zero-area triangles (collapsed poles) are skipped.
void grid_triangles(Mesh& mesh, int nu, int nv) {
  const auto at = [nv](int i, int j) { return i * (nv + 1) + j; };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      for (const IVec3 tri : {IVec3(at(i, j), at(i + 1, j), at(i + 1, j + 1)),
                              IVec3(at(i, j), at(i + 1, j + 1), at(i, j + 1))}) {
        const Vec3 p0 = mesh.positions[tri.x];
        if (glm::length(glm::cross(mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0)) > 0.0f) {
          mesh.triangles.push_back(tri);
        }
      }
    }
  }
  remove_unused_vertices(mesh);  // the corner of each collapsed pole cell
}

}  // namespace

Mesh make_uv_sphere(float radius, int segments, int rings) {
  require(radius > 0.0f && std::isfinite(radius), "make_uv_sphere", "radius", radius, "finite and > 0");
  require(segments >= 3, "make_uv_sphere", "segments", segments, ">= 3");
  require(rings >= 2, "make_uv_sphere", "rings", rings, ">= 2");
  Mesh mesh;
  // Rows of constant polar angle from +y down (i), columns of azimuth (j): ∂/∂i points down and
  // ∂/∂j east, so ∂/∂i × ∂/∂j points out.
  for (int i = 0; i <= rings; ++i) {
    const double theta = kPiD * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * kPiD * j / segments;
      // Exact zeros at the poles so the collapsed triangles there are recognised and dropped.
      const double s = (i == 0 || i == rings) ? 0.0 : std::sin(theta);
      const Vec3 n(float(s * std::sin(phi)),
                   float(i == 0       ? 1.0
                         : i == rings ? -1.0
                                      : std::cos(theta)),
                   float(s * std::cos(phi)));
      mesh.positions.push_back(radius * n);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(float(double(j) / segments), float(1.0 - double(i) / rings));
    }
  }
  grid_triangles(mesh, rings, segments);
  return mesh;
}

Mesh make_torus(float major_radius, float minor_radius, int major_segments, int minor_segments) {
  require(minor_radius > 0.0f && std::isfinite(minor_radius), "make_torus", "minor_radius", minor_radius,
          "finite and > 0");
  require(major_radius > minor_radius && std::isfinite(major_radius), "make_torus", "major_radius",
          major_radius, "finite and > minor_radius");
  require(major_segments >= 3, "make_torus", "major_segments", major_segments, ">= 3");
  require(minor_segments >= 3, "make_torus", "minor_segments", minor_segments, ">= 3");
  Mesh mesh;
  // ∂/∂φ × ∂/∂ψ points away from the tube's centre circle.
  for (int i = 0; i <= major_segments; ++i) {
    const double phi = 2.0 * kPiD * i / major_segments;
    for (int j = 0; j <= minor_segments; ++j) {
      const double psi = 2.0 * kPiD * j / minor_segments;
      const DVec3 n(std::cos(psi) * std::sin(phi), std::sin(psi), std::cos(psi) * std::cos(phi));
      const DVec3 centre(major_radius * std::sin(phi), 0.0, major_radius * std::cos(phi));
      mesh.positions.push_back(Vec3(centre + double(minor_radius) * n));
      mesh.normals.push_back(Vec3(n));
      mesh.uvs.emplace_back(float(double(i) / major_segments), float(double(j) / minor_segments));
    }
  }
  grid_triangles(mesh, major_segments, minor_segments);
  return mesh;
}

Mesh make_box(const Vec3& min, const Vec3& max) {
  for (int a = 0; a < 3; ++a) {
    if (!(min[a] < max[a]) || !std::isfinite(min[a]) || !std::isfinite(max[a])) {
      throw InvalidArgument(concat("make_box: expected finite min < max on every axis, got min[", a,
                                   "] = ", min[a], ", max[", a, "] = ", max[a]));
    }
  }
  struct Face {
    Vec3 n, u, v;  // outward normal and in-face axes with u x v = n
  };
  const Face faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                         {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                         {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  const Vec3 centre = 0.5f * (min + max), half = 0.5f * (max - min);
  Mesh mesh;
  for (const Face& f : faces) {
    const int base = int(mesh.positions.size());
    for (const Vec2 st : {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}) {
      // Components of u, v, n are 0 or ±1, so `half *` picks each axis' half extent exactly.
      const Vec3 p = centre + half * (f.n + (2.0f * st.x - 1.0f) * f.u + (2.0f * st.y - 1.0f) * f.v);
      mesh.positions.push_back(p);
      mesh.normals.push_back(f.n);
      mesh.uvs.push_back(st);
    }
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangles.emplace_back(base, base + 2, base + 3);
  }
  return mesh;
}

Mesh make_plane(const Vec3& center, const Vec3& normal, const Vec2& size, int divisions) {
  const float len = glm::length(normal);
  if (!(len > 0.0f) || !std::isfinite(len)) {
    throw InvalidArgument(concat("make_plane: normal must be a finite non-zero vector, got (", normal.x, ", ",
                                 normal.y, ", ", normal.z, ")"));
  }
  require(size.x > 0.0f && std::isfinite(size.x), "make_plane", "size[0]", size.x, "finite and > 0");
  require(size.y > 0.0f && std::isfinite(size.y), "make_plane", "size[1]", size.y, "finite and > 0");
  require(divisions >= 1, "make_plane", "divisions", divisions, ">= 1");
  const Vec3 n = normal / len;
  const Vec3 seed = std::abs(n.x) > 0.9f ? Vec3(0, 0, -1) : Vec3(1, 0, 0);
  const Vec3 t = glm::normalize(seed - n * glm::dot(n, seed));
  const Vec3 b = glm::cross(n, t);
  Mesh mesh;
  for (int i = 0; i <= divisions; ++i) {
    const float s = float(i) / float(divisions);
    for (int j = 0; j <= divisions; ++j) {
      const float q = float(j) / float(divisions);
      mesh.positions.push_back(center + (s - 0.5f) * size.x * t + (q - 0.5f) * size.y * b);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(s, q);
    }
  }
  grid_triangles(mesh, divisions, divisions);  // ∂/∂s × ∂/∂q = t × b = n
  return mesh;
}

}  // namespace envmap
