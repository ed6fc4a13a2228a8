// load_mesh on the tiny files written by tests/data/make_meshes.py (geometry stated there).
#include "envmap/geometry/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {
namespace {

std::string data(const char* name) { return std::string(ENVMAP_TEST_DATA_DIR) + "/" + name; }

float total_area(const Mesh& m) {
  float area = 0.0f;
  for (const IVec3& t : m.triangles) {
    area += 0.5f *
            glm::length(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
  }
  return area;
}

TEST(MeshIoTest, ObjQuadIsTriangulatedWithItsUvsAndNormals) {
  const Mesh m = load_mesh(data("quad.obj"));
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.vertex_count(), 4u);  // identical vertices joined
  EXPECT_NEAR(total_area(m), 1.0f, 1e-6f);
  ASSERT_EQ(m.uvs.size(), 4u);
  for (std::size_t v = 0; v < 4; ++v) {
    EXPECT_EQ(m.normals[v], Vec3(0, 0, 1));
    EXPECT_EQ(m.uvs[v], Vec2(m.positions[v].x, m.positions[v].y));  // vt equals (x, y) in the file
  }
}

TEST(MeshIoTest, PlyWithoutNormalsGetsAreaWeightedSmoothOnes) {
  const Mesh m = load_mesh(data("tetra.ply"));
  EXPECT_EQ(m.triangle_count(), 4u);
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_NEAR(total_area(m), 1.5f + 0.5f * std::sqrt(3.0f), 1e-5f);
  // The apex (0,0,0) touches three right triangles of area 1/2 with normals -x, -y, -z.
  const auto origin = std::find(m.positions.begin(), m.positions.end(), Vec3(0.0f)) - m.positions.begin();
  ASSERT_LT(origin, 4);
  EXPECT_NEAR(glm::length(m.normals[origin] - glm::normalize(Vec3(-1.0f))), 0.0f, 1e-6f);
}

TEST(MeshIoTest, StlKeepsItsFacetNormals) {
  const Mesh m = load_mesh(data("tetra.stl"));
  EXPECT_EQ(m.triangle_count(), 4u);
  for (const IVec3& t : m.triangles) {
    const Vec3 face =
        glm::normalize(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(glm::dot(m.normals[t[k]], face), 1.0f, 1e-5f);  // flat: facet normal
  }
}

TEST(MeshIoTest, GltfNodeTranslationIsApplied) {
  const Mesh m = load_mesh(data("triangle.gltf"));
  ASSERT_EQ(m.triangle_count(), 1u);
  std::vector<Vec3> p = m.positions;
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) { return a.x + 2 * a.y < b.x + 2 * b.y; });
  EXPECT_EQ(p[0], Vec3(1, 2, 3));
  EXPECT_EQ(p[1], Vec3(2, 2, 3));
  EXPECT_EQ(p[2], Vec3(1, 3, 3));
  EXPECT_NEAR(glm::length(m.normals[0] - Vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(MeshIoTest, ErrorsNameTheFileAndKind) {
  EXPECT_THROW(load_mesh(data("no_such_file.obj")), FileNotFound);
  try {
    load_mesh(data("corrupt.gltf"));
    FAIL() << "expected IoError";
  } catch (const FileNotFound&) {
    FAIL() << "corrupt file reported as missing";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.gltf"), std::string::npos) << e.what();
  }
  try {
    load_mesh(data("lines.obj"));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
  } catch (const IoError& e) {
    FAIL() << "a line-only file should be 'no triangles', got IoError: " << e.what();
  }
}

}  // namespace
}  // namespace envmap
