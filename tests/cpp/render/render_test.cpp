// Renders of the simplest scenes against closed forms: one triangle, the white furnace.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

#include "envmap/core/error.h"
#include "envmap/core/transform.h"
#include "envmap/environment/environment_map.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

// Möller-Trumbore in double precision: the independent oracle for a primary hit.
struct TriangleHit {
  double t, u, v;
};
std::optional<TriangleHit> hit_triangle(const DVec3& o, const DVec3& d, const DVec3 p[3]) {
  const DVec3 e1 = p[1] - p[0], e2 = p[2] - p[0], q = glm::cross(d, e2);
  const double det = glm::dot(e1, q);
  if (std::abs(det) < 1e-12) return std::nullopt;
  const DVec3 s = o - p[0], r = glm::cross(s, e1);
  const double u = glm::dot(s, q) / det, v = glm::dot(d, r) / det, t = glm::dot(e2, r) / det;
  if (u < 0 || v < 0 || u + v > 1 || t <= 0) return std::nullopt;
  return TriangleHit{t, u, v};
}

DVec3 pixel_direction(int i, int j, int w, int h, double fov) {  // eye on +z looking down -z, y up
  const double th = std::tan(fov * kPiD / 360.0);
  return glm::normalize(
      DVec3((2.0 * (i + 0.5) / w - 1.0) * th * w / h, (1.0 - 2.0 * (j + 0.5) / h) * th, -1.0));
}

Mesh one_triangle(const DVec3 p[3]) {
  Mesh mesh;
  for (int k = 0; k < 3; ++k) mesh.positions.push_back(Vec3(p[k]));
  mesh.triangles.push_back({0, 1, 2});
  return mesh;
}

class RenderOneTriangle : public ::testing::TestWithParam<Mode> {};

TEST_P(RenderOneTriangle, CoverageColourDepthAndIdMatchMollerTrumbore) {
  const DVec3 p[3] = {{-1.2, -0.9, -0.5}, {1.1, -0.6, 0.3}, {0.1, 1.3, -0.2}};
  const Color emitted(0.25f, 0.5f, 0.75f), background(0.125f);
  Scene scene(make_constant_environment(background));
  scene.add_mesh(one_triangle(p), Emissive{emitted});
  const int w = 40, h = 30;
  const double fov = 50.0;
  const Camera camera = Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, float(fov), w, h);
  RenderOptions options;
  options.mode = GetParam();
  options.aovs.add(Aov::Depth).add(Aov::ObjectId);
  const RenderResult result = render(scene, camera, options);
  ASSERT_EQ(result.image.width(), w);
  ASSERT_EQ(result.image.height(), h);
  int covered = 0, checked = 0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const auto hit = hit_triangle(DVec3(0, 0, 4), pixel_direction(i, j, w, h, fov), p);
      // Rays within 1e-4 (barycentric) of an edge may go either way in float: not judged.
      const bool near_edge = hit && (hit->u < 1e-4 || hit->v < 1e-4 || 1 - hit->u - hit->v < 1e-4);
      if (near_edge) continue;
      ++checked;
      const Color c = result.image.rgb(i, j);
      const Color expected = hit ? emitted : background;
      EXPECT_EQ(c, expected) << "pixel " << i << "," << j;
      EXPECT_EQ(result.aov(Aov::ObjectId)->at(i, j, 0), hit ? 0.0f : -1.0f) << i << "," << j;
      if (hit) {
        ++covered;
        // Float ray/triangle intersection at distance ~4: relative error ~1e-6.
        EXPECT_NEAR(result.aov(Aov::Depth)->at(i, j, 0), hit->t, 1e-4) << i << "," << j;
      } else {
        EXPECT_TRUE(std::isinf(result.aov(Aov::Depth)->at(i, j, 0)));
      }
    }
  }
  EXPECT_GT(covered, 100);  // the triangle covers a good part of the frame (141 pixels)
  EXPECT_GT(checked, w * h - 40);
}

INSTANTIATE_TEST_SUITE_P(Modes, RenderOneTriangle, ::testing::Values(Mode::EnvMap, Mode::FixedFunction));

TEST(RenderFurnace, MirrorAndGlassInUniformRadianceRenderOne) {
  // L = 1 everywhere: a mirror returns 1, glass F + (1 - F) = 1, the background 1.
  Scene scene(make_constant_environment(Color(1.0f)));
  scene.add_sphere({-0.6f, 0, 0}, 0.5f, Mirror{});
  scene.add_sphere({0.6f, 0, 0}, 0.5f, Glass{1.5f, Color(1.0f)});
  scene.add_teapot(3, Glass{2.417f, Color(1.0f)}, Role::Object, scale(Vec3(0.2f)));
  const Camera camera = Camera::look_at({0, 0.5f, 3}, {0, 0, 0}, {0, 1, 0}, 45.0f, 32, 24);
  for (Mode mode : {Mode::EnvMap, Mode::FixedFunction}) {
    for (Filter filter : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area}) {
      RenderOptions options;
      options.mode = mode;
      options.filter = filter;
      const RenderResult result = render(scene, camera, options);
      float worst = 0.0f;
      for (std::size_t k = 0; k < result.image.size(); ++k) {
        worst = std::max(worst, std::abs(result.image.data()[k] - 1.0f));
      }
      // Float Fresnel terms summing to one: a few ulps.
      EXPECT_LT(worst, 1e-5f) << mode_name(mode) << " " << filter_name(filter);
    }
  }
}

TEST(RenderFurnace, InsideGlassTotalInternalReflectionStillRendersOne) {
  // From inside a glass sphere most rays leave at steep angles or reflect totally; either way
  // the single-interface weights sum to one in a uniform environment.
  Scene scene(make_constant_environment(Color(1.0f)));
  scene.add_sphere({0, 0, 0}, 2.0f, Glass{1.5f, Color(1.0f)});
  const Camera camera = Camera::look_at({0, 0, 1.5f}, {0, 0, 0}, {0, 1, 0}, 120.0f, 24, 24);
  RenderOptions options;
  options.aovs.add(Aov::Direction);
  const RenderResult result = render(scene, camera, options);
  float worst = 0.0f;
  for (std::size_t k = 0; k < result.image.size(); ++k)
    worst = std::max(worst, std::abs(result.image.data()[k] - 1.0f));
  EXPECT_LT(worst, 1e-5f);
  // Some rays are totally reflected (the looked-up direction then points back inside).
  int reflected = 0;
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 24; ++i) {
      const Ray ray = camera.ray(i, j, 0, 1);
      const Vec3 d(result.aov(Aov::Direction)->at(i, j, 0), result.aov(Aov::Direction)->at(i, j, 1),
                   result.aov(Aov::Direction)->at(i, j, 2));
      reflected += glm::dot(d, ray.direction) < 0.0f;
    }
  }
  EXPECT_GT(reflected, 0);
}

TEST(RenderProgress, CountsEveryPixelAndHonoursCancel) {
  Scene scene(make_constant_environment(Color(0.5f)));
  scene.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  const Camera camera = Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 45.0f, 37, 21);
  Progress progress;
  render(scene, camera, RenderOptions{}, &progress);
  EXPECT_EQ(progress.fraction(), 1.0);
  Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(render(scene, camera, RenderOptions{}, &cancelled), Cancelled);
  Scene empty(make_constant_environment(Color(0.5f)));
  EXPECT_THROW(render(empty, camera, RenderOptions{}), InvalidArgument);
}

}  // namespace
}  // namespace envmap
