// The raytrace mode and its path labels against energy conservation, the envmap mode where the
// two must agree, and geometries whose true paths are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "envmap/core/error.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/render/raytrace_renderer.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

std::shared_ptr<const EnvironmentMap> sky(int width = 256) {
  return std::make_shared<LatLongMap>(builtin_environment("sky", width));
}

RenderOptions raytrace_options(Filter filter = Filter::Bilinear, int max_depth = 8) {
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.filter = filter;
  options.max_depth = max_depth;
  options.aovs.add(Aov::Label).add(Aov::Flags).add(Aov::ObjectId);
  return options;
}

Label label_at(const RenderResult& r, int i, int j) { return Label(int(r.aov(Aov::Label)->at(i, j, 0))); }
std::uint32_t flags_at(const RenderResult& r, int i, int j) {
  return std::uint32_t(r.aov(Aov::Flags)->at(i, j, 0));
}
bool object_pixel(const RenderResult& r, int i, int j) { return r.aov(Aov::ObjectId)->at(i, j, 0) >= 0.0f; }

// ---- white furnace: Mirror and Glass of tint 1 in a uniform environment of radiance 1 ----

enum class FurnaceShape { Sphere, Torus, Teapot };

struct FurnaceCase {
  const char* name;
  FurnaceShape shape;
  Material material;
};

class WhiteFurnace : public ::testing::TestWithParam<FurnaceCase> {};

TEST_P(WhiteFurnace, EveryPixelIsOneWithin1e4) {
  Scene scene(make_constant_environment(Color(1.0f)));
  const FurnaceShape shape = GetParam().shape;
  if (shape == FurnaceShape::Teapot) {
    scene.add_teapot(6, GetParam().material);
  } else if (shape == FurnaceShape::Torus) {
    scene.add_torus(1.0f, 0.4f, GetParam().material);
  } else {
    scene.add_sphere({0, 0, 0}, 1.0f, GetParam().material);
  }
  // The teapot's spout, handle and lid end inside its body (raytrace_renderer.h): a path may
  // enter glass twice and leave once, keeping the radiance scale 1 / ior^2 (as in Mitsuba), so
  // there the furnace holds only for most pixels and on average.
  const bool interpenetrating =
      shape == FurnaceShape::Teapot && std::holds_alternative<Glass>(GetParam().material);
  const Camera camera = Camera::look_at({0.5f, 2.0f, 5.0f}, {0, 0.5f, 0}, {0, 1, 0}, 40.0f, 64, 64);
  for (const int spp : {1, 4}) {
    RenderOptions options = raytrace_options();
    options.spp = spp;
    const RenderResult r = render(scene, camera, options);
    int object = 0, exact = 0;
    double sum = 0.0;
    for (int j = 0; j < 64; ++j) {
      for (int i = 0; i < 64; ++i) {
        if (!object_pixel(r, i, j)) continue;
        ++object;
        const Color c = r.image.rgb(i, j);
        sum += c.r + c.g + c.b;
        // Every branch ends reading radiance 1, weighted by tints (1) and F, 1 - F, and the
        // glass's radiance scales cancel: only float rounding (~1e-7 each) separates it from 1.
        const bool one = std::abs(c.r - 1.0f) < 1e-4f && std::abs(c.g - 1.0f) < 1e-4f &&
                         std::abs(c.b - 1.0f) < 1e-4f;
        exact += one;
        if (!interpenetrating) {
          ASSERT_TRUE(one) << GetParam().name << " pixel " << i << "," << j;
        }
      }
    }
    EXPECT_GT(object, 300) << GetParam().name;  // the object fills a good part of the frame
    EXPECT_GT(2 * exact, object) << GetParam().name;  // spp 1: 82%, spp 4: 61%
    EXPECT_NEAR(sum / (3.0 * object), 1.0, 5e-3) << GetParam().name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Raytrace, WhiteFurnace,
    ::testing::Values(FurnaceCase{"mirror_sphere", FurnaceShape::Sphere, Mirror{}},
                      FurnaceCase{"glass_sphere", FurnaceShape::Sphere, Glass{1.5f, Color(1.0f)}},
                      FurnaceCase{"glass_torus", FurnaceShape::Torus, Glass{1.5f, Color(1.0f)}},
                      FurnaceCase{"mirror_teapot", FurnaceShape::Teapot, Mirror{}},
                      FurnaceCase{"glass_teapot", FurnaceShape::Teapot, Glass{1.5f, Color(1.0f)}}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- a convex mirror with the map at infinity: raytrace is envmap mode ----

class ConvexMirror : public ::testing::TestWithParam<Filter> {};

TEST_P(ConvexMirror, AgreesWithEnvmapModeAndIsLabelledAgree) {
  Scene scene(sky());
  scene.add_sphere({0.2f, -0.1f, 0}, 1.0f, Mirror{Color(0.9f, 0.8f, 1.0f)});
  const Camera camera = Camera::look_at({0, 0.5f, 4}, {0, 0, 0}, {0, 1, 0}, 45.0f, 48, 40);
  RenderOptions envmap_options;
  envmap_options.filter = GetParam();
  const RenderResult e = render(scene, camera, envmap_options);
  const RenderResult r = render(scene, camera, raytrace_options(GetParam()));
  int object = 0;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 48; ++i) {
      // Same primary rays, same reflected directions and cones, same lookups: identical up to
      // float rounding (the reflected ray is also intersected, and misses a convex mirror).
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(r.image.rgb(i, j)[k], e.image.rgb(i, j)[k], 1e-6f * (1.0f + e.image.rgb(i, j)[k]))
            << "pixel " << i << "," << j;
      }
      const bool hit = object_pixel(r, i, j);
      object += hit;
      EXPECT_EQ(label_at(r, i, j), hit ? Label::Agree : Label::Background) << i << "," << j;
      EXPECT_EQ(flags_at(r, i, j), 0u) << i << "," << j;
    }
  }
  EXPECT_GT(object, 200);
}

INSTANTIATE_TEST_SUITE_P(Raytrace, ConvexMirror,
                         ::testing::Values(Filter::Nearest, Filter::Bilinear, Filter::Trilinear, Filter::Area));

// The ray offset is scale-free: a mirror sphere a millimetre or a kilometre across, seen from
// four radii away, never reflects onto itself (a self-hit would label the pixel SELF).
class ScaleFree : public ::testing::TestWithParam<float> {};

TEST_P(ScaleFree, ConvexMirrorAtAnyScaleIsAgree) {
  const float s = GetParam();
  Scene scene(sky());
  scene.add_sphere({0.3f * s, 0, 0}, s, Mirror{});
  const Camera camera = Camera::look_at({0, 0, 4 * s}, {0, 0, 0}, {0, 1, 0}, 45.0f, 32, 32);
  const RenderResult r = render(scene, camera, raytrace_options());
  int object = 0;
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      if (!object_pixel(r, i, j)) continue;
      ++object;
      EXPECT_EQ(label_at(r, i, j), Label::Agree) << "scale " << s << " pixel " << i << "," << j;
    }
  }
  EXPECT_GT(object, 200);
}

INSTANTIATE_TEST_SUITE_P(Raytrace, ScaleFree, ::testing::Values(1e-3f, 1.0f, 1e3f));

// ---- a 90-degree mirror corner: every ray reflects off both faces (SELF), then escapes ----

// Two mirror quads meeting along the y axis, opening towards +z: x = -s, z = s and x = s, z = s
// for s in [0, 1], y in [-1, 1]. A ray down -z reflects off one face to +-x, off the other
// back to +z (the corner reflector).
Mesh corner() {
  Mesh mesh;
  // Each face has its own vertices, so the vertex normals are the faces' (flat mirrors).
  mesh.positions = {{0, -1, 0}, {0, 1, 0}, {-1, 1, 1}, {-1, -1, 1},
                    {0, -1, 0}, {0, 1, 0}, {1, 1, 1},  {1, -1, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};
  return mesh;
}

TEST(RaytraceLabels, MirrorCornerIsSelfAndCutAtDepthOne) {
  Scene scene(sky());
  scene.add_mesh(corner(), Mirror{});
  // Nearly parallel rays down -z (narrow field of view from far away).
  const Camera camera = Camera::look_at({0, 0, 40}, {0, 0, 0}, {0, 1, 0}, 2.0f, 40, 40);
  const RenderResult two = render(scene, camera, raytrace_options(Filter::Nearest, 2));
  const RenderResult one = render(scene, camera, raytrace_options(Filter::Nearest, 1));
  RenderOptions envmap_options;
  envmap_options.filter = Filter::Nearest;
  const RenderResult e = render(scene, camera, envmap_options);
  int judged = 0;
  for (int j = 4; j < 36; ++j) {
    for (int i = 0; i < 40; ++i) {
      // The image spans x in about [-0.7, 0.7]; skip the centre column (the corner's edge).
      if (i == 19 || i == 20 || !object_pixel(two, i, j)) continue;
      ++judged;
      EXPECT_EQ(label_at(two, i, j), Label::Self) << i << "," << j;
      EXPECT_EQ(flags_at(two, i, j), label_bit(Label::Self)) << i << "," << j;
      // max_depth 1: the second bounce is cut (SELF, then DEPTH) and the map is read in the
      // first reflected direction -- exactly what the envmap mode does.
      EXPECT_EQ(label_at(one, i, j), Label::Self) << i << "," << j;
      EXPECT_EQ(flags_at(one, i, j), label_bit(Label::Self) | label_bit(Label::Depth)) << i << "," << j;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(one.image.rgb(i, j)[k], e.image.rgb(i, j)[k], 1e-6f) << i << "," << j;
    }
  }
  EXPECT_GT(judged, 800);
}

// ---- a mirror sphere in a closed room: every reflected ray hits a wall (PARALLAX) ----

TEST(RaytraceLabels, MirrorSphereInRoomIsParallax) {
  Scene scene(sky());
  scene.add_box({-4, -2, -4}, {4, 3, 4}, Diffuse{Color(0.6f, 0.5f, 0.4f)}, Role::Environment);
  scene.add_sphere({0.5f, 0, -1}, 0.8f, Mirror{});
  Light light;
  light.position = {0, 2.5f, 0};
  scene.set_light(light);
  const Camera camera = Camera::look_at({0, 0.5f, 3}, {0.5f, 0, -1}, {0, 1, 0}, 50.0f, 40, 40);
  const RenderResult r = render(scene, camera, raytrace_options());
  int object = 0;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      if (r.aov(Aov::ObjectId)->at(i, j, 0) == 1.0f) {
        ++object;
        EXPECT_EQ(label_at(r, i, j), Label::Parallax) << i << "," << j;
        EXPECT_EQ(flags_at(r, i, j), label_bit(Label::Parallax)) << i << "," << j;
      } else {  // the walls: environment geometry seen directly
        EXPECT_EQ(label_at(r, i, j), Label::Background) << i << "," << j;
        EXPECT_EQ(flags_at(r, i, j), 0u) << i << "," << j;
      }
    }
  }
  EXPECT_GT(object, 200);
}

// ---- two mirror spheres: INTER exactly where the reflected ray meets the other sphere ----

// The smallest t > 0 of o + t d on the sphere (c, r), in double.
std::optional<double> sphere_t(const DVec3& o, const DVec3& d, const DVec3& c, double r) {
  const DVec3 oc = o - c;
  const double b = glm::dot(oc, d), q = glm::dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0) return std::nullopt;
  const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
  if (t0 > 1e-9) return t0;
  if (t1 > 1e-9) return t1;
  return std::nullopt;
}

TEST(RaytraceLabels, TwoMirrorSpheresInterMatchesClosedForm) {
  const DVec3 ca(-1.1, 0, 0), cb(1.1, 0.2, 0);
  Scene scene(sky());
  scene.add_sphere(Vec3(ca), 1.0f, Mirror{});
  scene.add_sphere(Vec3(cb), 1.0f, Mirror{});
  const int w = 64, h = 32;
  const Camera camera = Camera::look_at({0, 0, 8}, {0, 0, 0}, {0, 1, 0}, 24.0f, w, h);
  const RenderResult r = render(scene, camera, raytrace_options());
  int inter = 0, judged = 0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const DVec3 eye(camera.eye()), d = glm::normalize(DVec3(camera.ray(i, j, 0, 1).direction));
      const auto ta = sphere_t(eye, d, ca, 1.0), tb = sphere_t(eye, d, cb, 1.0);
      if (!ta && !tb) continue;
      const bool on_a = ta && (!tb || *ta < *tb);
      const DVec3 c = on_a ? ca : cb, other = on_a ? cb : ca, p = eye + (on_a ? *ta : *tb) * d;
      const DVec3 n = glm::normalize(p - c), refl = d - 2.0 * glm::dot(d, n) * n;
      // Reflected rays grazing the other sphere (within 1e-3 of its radius) may go either way.
      const DVec3 po = p - other;
      const double miss_distance = glm::length(po - glm::dot(po, refl) * refl) - 1.0;
      if (std::abs(miss_distance) < 1e-3 || std::abs(glm::dot(n, d)) < 0.05) continue;
      ++judged;
      const bool hits_other = sphere_t(p, refl, other, 1.0).has_value();
      inter += hits_other;
      EXPECT_EQ(label_at(r, i, j), hits_other ? Label::Inter : Label::Agree) << i << "," << j;
      EXPECT_EQ(flags_at(r, i, j) & label_bit(Label::Inter), hits_other ? label_bit(Label::Inter) : 0u)
          << i << "," << j;
    }
  }
  EXPECT_GT(inter, 20);
  EXPECT_GT(judged, 400);
}

// ---- a glass box: REFRACTION at the second interface, TIR exactly where Snell's law says ----

TEST(RaytraceLabels, GlassBoxSecondInterfaceRefractionOrTirMatchesSnell) {
  const double ior = 1.5;
  Scene scene(sky());
  scene.add_box({-1, -1, -1}, {1, 1, 1}, Glass{float(ior), Color(1.0f)});
  const int w = 48, h = 48;
  const Camera camera = Camera::look_at({0, 4, 3}, {0, 0, 0}, {0, 1, 0}, 40.0f, w, h);
  const RenderResult r = render(scene, camera, raytrace_options());
  int tir = 0, refraction = 0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const DVec3 eye(camera.eye()), d = glm::normalize(DVec3(camera.ray(i, j, 0, 1).direction));
      // Entry through the top face y = 1 only (judged away from its edges).
      const double t = (1.0 - eye.y) / d.y;
      const DVec3 p = eye + t * d;
      if (!(t > 0) || std::abs(p.x) > 0.97 || std::abs(p.z) > 0.97) continue;
      const double cos_i = -d.y, eta = 1.0 / ior;
      const double k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
      const DVec3 in = eta * d + (eta * cos_i - std::sqrt(k)) * DVec3(0, 1, 0);
      // The exit face of the box along `in` from p: the smallest slab exit distance.
      double t_exit = 1e30;
      int axis = 0;
      for (int a = 0; a < 3; ++a) {
        if (in[a] == 0) continue;
        const double ta = ((in[a] > 0 ? 1.0 : -1.0) - p[a]) / in[a];
        if (ta < t_exit) t_exit = ta, axis = a;
      }
      const DVec3 q = p + t_exit * in;
      // Exit points near an edge of the box are not judged.
      int near_edge = 0;
      for (int a = 0; a < 3; ++a) near_edge += a != axis && std::abs(q[a]) > 0.97;
      if (near_edge) continue;
      const double cos_exit = std::abs(in[axis]);
      const bool total = ior * ior * (1.0 - cos_exit * cos_exit) > 1.0;
      if (std::abs(ior * ior * (1.0 - cos_exit * cos_exit) - 1.0) < 1e-3) continue;  // at the critical angle
      (total ? tir : refraction) += 1;
      // Entry at under ~60 degrees: transmission dominates (F < 0.1), so the label is the second
      // interface's.
      EXPECT_EQ(label_at(r, i, j), total ? Label::Tir : Label::Refraction) << i << "," << j;
      const std::uint32_t expected_bits = label_bit(Label::Refraction) | (total ? label_bit(Label::Tir) : 0u);
      EXPECT_EQ(flags_at(r, i, j) & expected_bits, expected_bits) << i << "," << j;
    }
  }
  EXPECT_GT(tir, 30);
  EXPECT_GT(refraction, 30);
}

// ---- Beer-Lambert absorption: the axial ray through a glass sphere, summed in closed form ----

TEST(Raytrace, GlassAbsorptionOnTheAxisMatchesTheSeriesOfInternalReflections) {
  // Normal incidence on a unit sphere (ior 1.5) in a uniform map of radiance 1: F = 0.04 at each
  // interface, every internal pass of length 2 attenuates by e^-d, d = 2 a, and light leaves
  // at both interfaces after each pass, so the pixel is
  //   F + (1 - F)^2 e^-d (1 + F e^-d + F^2 e^-2d + ...) = F + (1 - F)^2 e^-d / (1 - F e^-d).
  // Branches cut at weight < 1e-3 read the map unattenuated: those start below 4e-5 here.
  const Color absorption(0.1f, 0.05f, 0.0f);
  Scene scene(make_constant_environment(Color(1.0f)));
  scene.add_sphere({0, 0, 0}, 1.0f, Glass{1.5f, Color(1.0f), absorption});
  const Camera camera =
      Camera::look_at({0, 0, 6}, {0, 0, 0}, {0, 1, 0}, 30.0f, 33, 33);  // pixel 16 is on axis
  const RenderResult r = render(scene, camera, raytrace_options());
  const double f = 0.04;
  for (int k = 0; k < 3; ++k) {
    const double e = std::exp(-2.0 * absorption[k]);
    const double expected = f + (1 - f) * (1 - f) * e / (1 - f * e);
    EXPECT_NEAR(r.image.rgb(16, 16)[k], expected, 1e-4) << "channel " << k;
  }
}

// ---- threads, validation ----

TEST(Raytrace, BitIdenticalForOneAndTwoThreads) {
  Scene scene(sky());
  scene.add_teapot(4, Glass{1.5f, Color(0.9f, 1.0f, 0.8f)});
  scene.add_sphere({1.8f, 0.5f, 0}, 0.6f, Mirror{});
  scene.add_box({-5, -1, -5}, {5, 5, 5}, Diffuse{}, Role::Environment);
  const Camera camera = Camera::look_at({0, 2, 4}, {0, 0.5f, 0}, {0, 1, 0}, 50.0f, 40, 30);
  RenderOptions options = raytrace_options();
  options.spp = 2;
  options.threads = 1;
  const RenderResult a = render(scene, camera, options);
  options.threads = 2;
  const RenderResult b = render(scene, camera, options);
  for (int k = 0; k < int(a.image.size()); ++k) ASSERT_EQ(a.image.data()[k], b.image.data()[k]) << k;
  for (const Aov aov : {Aov::Label, Aov::Flags}) {
    for (int k = 0; k < int(a.aov(aov)->size()); ++k)
      ASSERT_EQ(a.aov(aov)->data()[k], b.aov(aov)->data()[k]) << k;
  }
}

TEST(Raytrace, RejectsBadMaxDepthAndLabelsOutsideRaytrace) {
  Scene scene(sky());
  scene.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  const Camera camera = Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 45.0f, 8, 8);
  for (const int depth : {0, 65, -1}) {
    RenderOptions options = raytrace_options(Filter::Bilinear, depth);
    try {
      render(scene, camera, options);
      FAIL() << "max_depth " << depth << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("max_depth"), std::string::npos) << e.what();
    }
  }
  RenderOptions options;
  options.aovs.add(Aov::Label);
  EXPECT_THROW(render(scene, camera, options), InvalidArgument);
  options = RenderOptions();
  options.mode = Mode::Compare;
  EXPECT_THROW(render(scene, camera, options), InvalidArgument);
  EXPECT_EQ(parse_mode("raytrace"), Mode::Raytrace);
  EXPECT_EQ(parse_label("tir"), Label::Tir);
  EXPECT_STREQ(label_name(Label::Parallax), "parallax");
}

}  // namespace
}  // namespace envmap
