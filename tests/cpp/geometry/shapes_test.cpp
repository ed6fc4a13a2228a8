// Procedural shapes against their defining equations; the same winding check for every shape.
#include "envmap/geometry/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

#include "envmap/core/error.h"

namespace envmap {
namespace {

struct ShapeCase {
  const char* name;
  std::function<Mesh()> make;
};

class ShapeTest : public testing::TestWithParam<ShapeCase> {};

TEST_P(ShapeTest, ValidUnitNormalsUvsInRangeAndOutwardWinding) {
  const Mesh mesh = GetParam().make();
  validate(mesh, GetParam().name);
  ASSERT_EQ(mesh.normals.size(), mesh.vertex_count());
  ASSERT_EQ(mesh.uvs.size(), mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    EXPECT_NEAR(glm::length(mesh.normals[v]), 1.0f, 1e-6f) << v;
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(mesh.uvs[v][k], 0.0f) << v;
      EXPECT_LE(mesh.uvs[v][k], 1.0f) << v;
    }
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const IVec3 tri = mesh.triangles[t];
    const Vec3 p0 = mesh.positions[tri.x];
    const Vec3 face = glm::cross(mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0);
    ASSERT_GT(glm::length(face), 0.0f) << "zero-area triangle " << t;
    for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(face, mesh.normals[tri[k]]), 0.0f) << "triangle " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, ShapeTest,
    testing::Values(
        ShapeCase{"sphere", [] { return make_uv_sphere(2.0f, 12, 6); }},
        ShapeCase{"torus", [] { return make_torus(1.0f, 0.3f, 16, 8); }},
        ShapeCase{"box", [] { return make_box(Vec3(-1, 0, 2), Vec3(3, 1, 2.5f)); }},
        ShapeCase{"floor", [] { return make_plane(Vec3(0, -1, 0), Vec3(0, 3, 0), Vec2(4, 2), 3); }},
        ShapeCase{"wall", [] { return make_plane(Vec3(5, 0, 0), Vec3(-1, 0, 0), Vec2(1, 1), 1); }}),
    [](const testing::TestParamInfo<ShapeCase>& info) { return std::string(info.param.name); });

TEST(ShapesTest, SphereVerticesLieOnTheSphereWithExactNormalsAndDocumentedUvs) {
  const Mesh m = make_uv_sphere(2.0f, 8, 4);
  EXPECT_EQ(m.vertex_count(), 9u * 5u - 2u);  // each pole row's last vertex is used by no triangle
  EXPECT_EQ(m.triangle_count(), 2u * 8u * 4u - 2u * 8u);  // one triangle per pole cell
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_NEAR(glm::length(m.positions[v]), 2.0f, 1e-6f);
    EXPECT_NEAR(glm::length(m.normals[v] - m.positions[v] / 2.0f), 0.0f, 1e-6f);
  }
  // Vertex (ring 2 = equator, segment 2 = φ 90°) is +x at u = 0.25, v = 0.5 (one pole vertex
  // removed before it).
  const std::size_t v = 2 * 9 + 2 - 1;
  EXPECT_NEAR(glm::length(m.positions[v] - Vec3(2, 0, 0)), 0.0f, 1e-6f);
  EXPECT_NEAR(m.uvs[v].x, 0.25f, 1e-7f);
  EXPECT_NEAR(m.uvs[v].y, 0.5f, 1e-7f);
  EXPECT_EQ(m.positions[0], Vec3(0, 2, 0));
  EXPECT_EQ(m.uvs[0].y, 1.0f);
}

TEST(ShapesTest, TorusPointsAreMinorRadiusFromTheCentreCircle) {
  const Mesh m = make_torus(2.0f, 0.5f, 24, 12);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3 p = m.positions[v];
    const Vec3 c = 2.0f * glm::normalize(Vec3(p.x, 0.0f, p.z));
    EXPECT_NEAR(glm::length(p - c), 0.5f, 1e-5f);
    EXPECT_NEAR(glm::length(m.normals[v] - (p - c) / 0.5f), 0.0f, 1e-5f);
  }
}

TEST(ShapesTest, BoxHasTwelveTrianglesAndHardAxisNormals) {
  const Mesh m = make_box(Vec3(-1, -2, -3), Vec3(1, 2, 3));
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(m.vertex_count(), 24u);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3 n = m.normals[v], p = m.positions[v];
    EXPECT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
    EXPECT_EQ(glm::dot(p, n), glm::dot(Vec3(1, 2, 3), glm::abs(n)));  // on the face it names
  }
}

TEST(ShapesTest, FloorPlaneHasTheDocumentedTangentFrame) {
  const Mesh m = make_plane(Vec3(0, -1, 0), Vec3(0, 1, 0), Vec2(4, 2), 1);
  // uv (0,0) at center - t w/2 - b h/2 with t = +x, b = n x t = -z.
  EXPECT_EQ(m.positions[0], Vec3(-2, -1, 1));
  EXPECT_EQ(m.uvs[0], Vec2(0, 0));
  EXPECT_EQ(m.positions[3], Vec3(2, -1, -1));
  EXPECT_EQ(m.uvs[3], Vec2(1, 1));
}

TEST(ShapesTest, BadArgumentsThrow) {
  EXPECT_THROW(make_uv_sphere(1.0f, 2, 4), InvalidArgument);
  EXPECT_THROW(make_uv_sphere(-1.0f), InvalidArgument);
  EXPECT_THROW(make_torus(0.2f, 0.5f), InvalidArgument);
  EXPECT_THROW(make_box(Vec3(0), Vec3(1, 0, 1)), InvalidArgument);
  EXPECT_THROW(make_plane(Vec3(0), Vec3(0)), InvalidArgument);
  EXPECT_THROW(make_plane(Vec3(0), Vec3(0, 1, 0), Vec2(1), 0), InvalidArgument);
}

}  // namespace
}  // namespace envmap
