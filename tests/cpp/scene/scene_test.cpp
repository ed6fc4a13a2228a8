// Scene bookkeeping: ids, remembered sources and transforms, sphere transforms, rebuilds.
#include <gtest/gtest.h>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/scene/scene.h"

namespace envmap {
namespace {

TEST(RenderScene, IdsAreDenseAndSourcesAreRemembered) {
  Scene scene(make_constant_environment(Color(1.0f)));
  const Mat4 m = translate(Vec3(1, 2, 3)) * rotate(30.0, Vec3(0, 1, 0)) * scale(Vec3(2.0f));
  EXPECT_EQ(scene.add_sphere({0.5f, 0, 0}, 0.25f, Mirror{}, Role::Object, m), 0u);
  EXPECT_EQ(scene.add_torus(1.0f, 0.3f, Glass{}, Role::Object), 1u);
  EXPECT_EQ(scene.add_plane({4, 5}, 3, Diffuse{}, Role::Environment), 2u);
  EXPECT_EQ(scene.add_box({-1, -1, -1}, {1, 2, 3}, Emissive{}), 3u);
  EXPECT_EQ(scene.add_teapot(2, Phong{}), 4u);
  ASSERT_EQ(scene.objects().size(), 5u);
  EXPECT_STREQ(source_kind(scene.object(2).source), "plane");
  EXPECT_EQ(std::get<PlaneSource>(scene.object(2).source).divisions, 3);
  EXPECT_EQ(scene.object(2).role, Role::Environment);
  EXPECT_EQ(std::get<TeapotSource>(scene.object(4).source).level, 2);
  EXPECT_EQ(scene.object(0).world_from_object, m);
  // A similarity keeps the sphere exact: centre moved by m, radius scaled by 2.
  const SceneObject& sphere = scene.object(0);
  EXPECT_TRUE(sphere.is_sphere);
  EXPECT_NEAR(glm::length(sphere.center - transform_point(m, Vec3(0.5f, 0, 0))), 0.0f, 1e-5f);
  EXPECT_NEAR(sphere.radius, 0.5f, 1e-6f);
  // Its fixed-function tessellation lies on that sphere.
  for (const Vec3& p : sphere.mesh.positions) EXPECT_NEAR(glm::length(p - sphere.center), 0.5f, 1e-5f);
  EXPECT_THROW(scene.object(5), InvalidArgument);
}

TEST(RenderScene, RejectsBadObjects) {
  Scene scene(make_constant_environment(Color(1.0f)));
  EXPECT_THROW(scene.add_sphere({0, 0, 0}, 1.0f, Mirror{}, Role::Object, scale(Vec3(1, 2, 1))),
               InvalidArgument);
  EXPECT_THROW(scene.add_sphere({0, 0, 0}, 0.0f, Mirror{}), InvalidArgument);
  EXPECT_THROW(scene.add_sphere({0, 0, 0}, 1.0f, Glass{-1.0f, Color(1)}), InvalidArgument);
  EXPECT_THROW(scene.add_torus(0.5f, 1.0f, Mirror{}), InvalidArgument);
  EXPECT_THROW(scene.add_box({0, 0, 0}, {1, 0, 1}, Mirror{}), InvalidArgument);
  EXPECT_THROW(scene.add_teapot(0, Mirror{}), InvalidArgument);
  EXPECT_THROW(scene.add_mesh(Mesh{}, Mirror{}), InvalidArgument);
  EXPECT_THROW(scene.add_plane({1, 1}, 1, Mirror{}, Role::Object, scale(Vec3(1, 0, 1))), InvalidArgument);
  EXPECT_THROW(scene.add_mesh_file("/nonexistent/envmap-mesh.obj", Mirror{}), FileNotFound);
  EXPECT_THROW(Scene(nullptr), InvalidArgument);
  EXPECT_TRUE(scene.objects().empty());  // nothing half-added
}

TEST(RenderScene, EmbreeSceneIsRebuiltWhenObjectsChange) {
  Scene scene(make_constant_environment(Color(1.0f)));
  scene.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  Ray ray;
  ray.origin = Vec3(3, 0, 5);
  ray.direction = Vec3(0, 0, -1);
  EXPECT_FALSE(scene.embree_scene().intersect(ray).has_value());
  scene.add_sphere({3, 0, 0}, 1.0f, Mirror{});
  const auto hit = scene.embree_scene().intersect(ray);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->geometry_id, 1u);
  EXPECT_NEAR(hit->t, 4.0f, 1e-5f);
  // The tessellated variant hits the inscribed polyhedron a little farther away.
  const auto facet = scene.embree_scene(true).intersect(ray);
  ASSERT_TRUE(facet.has_value());
  EXPECT_GE(facet->t, 4.0f - 1e-5f);
  EXPECT_LT(facet->t, 4.01f);
  const Scene copy = scene;
  EXPECT_EQ(copy.objects().size(), 2u);
  EXPECT_TRUE(copy.embree_scene().intersect(ray).has_value());
}

TEST(RenderScene, CannotChangeWhileInUse) {
  Scene scene(make_constant_environment(Color(1.0f)));
  scene.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  {
    const Scene::InUse in_use(scene);
    EXPECT_THROW(scene.add_sphere({3, 0, 0}, 1.0f, Mirror{}), Error);
    EXPECT_THROW(scene.set_material(0, Glass{}), Error);
    EXPECT_THROW(scene.set_light(Light{}), Error);
    EXPECT_THROW(scene.set_environment(make_constant_environment(Color(0.5f))), Error);
    const Scene copy = scene;  // a copy is a different scene, free to change
    Scene changed = copy;
    EXPECT_NO_THROW(changed.add_sphere({3, 0, 0}, 1.0f, Mirror{}));
  }
  EXPECT_NO_THROW(scene.add_sphere({3, 0, 0}, 1.0f, Mirror{}));
  EXPECT_EQ(scene.objects().size(), 2u);
}

}  // namespace
}  // namespace envmap
