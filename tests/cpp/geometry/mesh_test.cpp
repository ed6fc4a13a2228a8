// Mesh validation, area-weighted normals and transformed() against closed forms.
#include "envmap/geometry/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/geometry/shapes.h"

namespace envmap {
namespace {

Mesh two_triangles() {
  // A big triangle in z = 0 and a small one in x = 0 sharing the edge (0,0,0)-(0,1,0).
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(3, 0, 0), Vec3(0, 0, 1)};
  m.triangles = {IVec3(0, 2, 1), IVec3(0, 1, 3)};
  return m;
}

void expect_message(const Mesh& m, const std::string& needle) {
  try {
    validate(m, "my mesh");
    ADD_FAILURE() << "expected InvalidArgument containing '" << needle << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("my mesh"), std::string::npos) << e.what();
  }
}

TEST(MeshTest, ValidateNamesTheOffendingIndexAndValue) {
  EXPECT_NO_THROW(validate(two_triangles()));
  Mesh m = two_triangles();
  m.triangles[1].z = 7;
  expect_message(m, "triangle 1 vertex index 7 out of range [0, 4)");
  m = two_triangles();
  m.triangles[0].y = -1;
  expect_message(m, "triangle 0 vertex index -1");
  m = two_triangles();
  m.positions[2].y = NAN;
  expect_message(m, "vertex 2 position is not finite");
  m = two_triangles();
  m.normals.resize(3, Vec3(0, 0, 1));
  expect_message(m, "3 normals for 4 vertices");
  m = two_triangles();
  m.uvs.resize(5);
  expect_message(m, "5 uvs for 4 vertices");
  m = two_triangles();
  m.triangles.clear();
  expect_message(m, "no triangles");
}

TEST(MeshTest, VertexNormalsAreAreaWeighted) {
  const std::vector<Vec3> n = compute_vertex_normals(two_triangles());
  // Triangle 0: (3,0,0) x (0,1,0) = (0,0,3) (area 1.5); triangle 1: (0,1,0) x (0,0,1) = (1,0,0) (area 0.5).
  const Vec3 shared = glm::normalize(Vec3(1, 0, 3));
  EXPECT_NEAR(glm::length(n[0] - shared), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(n[1] - shared), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(n[2] - Vec3(0, 0, 1)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(n[3] - Vec3(1, 0, 0)), 0.0f, 1e-6f);
}

TEST(MeshTest, ComputedNormalsOfAFineSphereApproachTheExactOnes) {
  Mesh sphere = make_uv_sphere(1.0f, 96, 48);
  const std::vector<Vec3> n = compute_vertex_normals(sphere);
  // Chord error of a 3.75° facet: normals within 1 - cos(2°) of the exact ones.
  for (std::size_t v = 0; v < n.size(); ++v) EXPECT_GT(glm::dot(n[v], sphere.normals[v]), 0.9994f) << v;
}

TEST(MeshTest, NormalsTransformByTheInverseTransposeUnderNonUniformScale) {
  // A unit sphere scaled by (a, b, c) is the ellipsoid x²/a² + y²/b² + z²/c² = 1, whose normal
  // at p is ∝ (x/a², y/b², z/c²).
  const Vec3 abc(3.0f, 0.5f, 1.5f);
  const Mat4 m = translate(Vec3(1, 2, 3)) * rotate(30.0, Vec3(0, 1, 0)) * scale(abc);
  const Mesh sphere = make_uv_sphere(1.0f, 32, 16);
  const Mesh e = transformed(sphere, m);
  ASSERT_EQ(e.normals.size(), sphere.normals.size());
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    const Vec3 p = sphere.positions[v] * abc;  // in the ellipsoid's own frame
    const Vec3 expected = transform_vector(rotate(30.0, Vec3(0, 1, 0)), glm::normalize(p / (abc * abc)));
    EXPECT_GT(glm::dot(e.normals[v], expected), 1.0f - 1e-5f) << v;
    EXPECT_NEAR(glm::length(e.normals[v]), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(e.positions[v] - transform_point(m, sphere.positions[v])), 0.0f, 1e-5f);
  }
}

TEST(MeshTest, RemoveUnusedVerticesRenumbersTrianglesAndAttributes) {
  Mesh m = two_triangles();
  m.positions.insert(m.positions.begin(), Vec3(9.0f));  // unused vertex 0
  m.uvs = {Vec2(9), Vec2(0), Vec2(1), Vec2(2), Vec2(3)};
  for (IVec3& t : m.triangles) t += IVec3(1);
  remove_unused_vertices(m);
  const Mesh ref = two_triangles();
  EXPECT_EQ(m.positions, ref.positions);
  EXPECT_EQ(m.triangles, ref.triangles);
  EXPECT_EQ(m.uvs, (std::vector<Vec2>{Vec2(0), Vec2(1), Vec2(2), Vec2(3)}));
  EXPECT_TRUE(m.normals.empty());
}

TEST(MeshTest, MirroringTransformKeepsWindingOutward) {
  const Mesh box = transformed(make_box(), scale(Vec3(-1.0f, 2.0f, 1.0f)));
  for (const IVec3& tri : box.triangles) {
    const Vec3 p0 = box.positions[tri.x];
    const Vec3 face = glm::cross(box.positions[tri.y] - p0, box.positions[tri.z] - p0);
    EXPECT_GT(glm::dot(face, box.normals[tri.x]), 0.0f);
    EXPECT_GT(glm::dot(face, p0 + box.positions[tri.y] + box.positions[tri.z]), 0.0f);  // centroid direction
  }
}

}  // namespace
}  // namespace envmap

namespace envmap {
namespace {

// The unit cube from 8 shared corners, 12 CCW-from-outside triangles, no normals (as an OBJ
// without vn lines arrives).
Mesh eight_vertex_cube() {
  Mesh m;
  for (int k = 0; k < 8; ++k) m.positions.emplace_back(float(k & 1), float((k >> 1) & 1), float((k >> 2) & 1));
  m.triangles = {IVec3(0, 2, 3), IVec3(0, 3, 1), IVec3(4, 5, 7), IVec3(4, 7, 6),   // z = 0, z = 1
                 IVec3(0, 1, 5), IVec3(0, 5, 4), IVec3(2, 6, 7), IVec3(2, 7, 3),   // y = 0, y = 1
                 IVec3(0, 4, 6), IVec3(0, 6, 2), IVec3(1, 3, 7), IVec3(1, 7, 5)};  // x = 0, x = 1
  return m;
}

TEST(MeshTest, CreaseNormalsOfACubeAreItsSixFaceNormals) {
  const Mesh cube = eight_vertex_cube();
  validate(cube);
  for (float angle : {0.0f, 60.0f, 89.0f}) {
    const Mesh out = with_crease_normals(cube, angle);
    validate(out);
    EXPECT_EQ(out.vertex_count(), 24u) << angle;  // 4 corners per face
    for (std::size_t t = 0; t < out.triangle_count(); ++t) {
      const IVec3& tri = out.triangles[t];
      const Vec3 p0 = out.positions[tri.x], p1 = out.positions[tri.y], p2 = out.positions[tri.z];
      const Vec3 face = glm::normalize(glm::cross(p1 - p0, p2 - p0));
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(out.normals[tri[k]], face) << "angle " << angle << " triangle " << t;  // exactly an axis
        EXPECT_EQ(out.positions[tri[k]], cube.positions[cube.triangles[t][k]]);
      }
    }
  }
}

TEST(MeshTest, CreaseAngleAbove90SmoothsTheCubeAnd180IsComputeVertexNormals) {
  const Mesh cube = eight_vertex_cube();
  const Mesh smooth = with_crease_normals(cube, 180.0f);
  EXPECT_EQ(smooth.vertex_count(), 8u);
  EXPECT_EQ(smooth.triangles, cube.triangles);
  EXPECT_EQ(smooth.normals, compute_vertex_normals(cube));  // bit for bit
  // Corner (0,0,0): the area-weighted mean of -x, -y, -z, each face counted with both of its
  // triangles' areas there (two triangles of -z and -x and -y meet at it, see the list above).
  const Vec3 n0 = smooth.normals[0];
  EXPECT_NEAR(n0.x, n0.y, 1e-6f);
  EXPECT_LT(n0.x, 0.0f);
  EXPECT_EQ(with_crease_normals(cube, 91.0f).vertex_count(), 8u);
}

TEST(MeshTest, CreaseNormalsLeaveAFineSphereSmooth) {
  Mesh sphere = make_uv_sphere(1.0f, 96, 48);
  const std::vector<Vec3> exact = sphere.normals;
  sphere.normals.clear();
  const Mesh out = with_crease_normals(sphere);  // facets 3.75 degrees apart: no crease
  ASSERT_EQ(out.vertex_count(), sphere.vertex_count());
  for (std::size_t v = 0; v < out.vertex_count(); ++v) EXPECT_GT(glm::dot(out.normals[v], exact[v]), 0.9994f) << v;
}

TEST(MeshTest, CreaseAngleMustBeFiniteAndNonNegative) {
  EXPECT_THROW(with_crease_normals(eight_vertex_cube(), -1.0f), InvalidArgument);
  EXPECT_THROW(with_crease_normals(eight_vertex_cube(), std::nanf("")), InvalidArgument);
}

}  // namespace
}  // namespace envmap
