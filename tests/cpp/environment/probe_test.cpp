// Parallax-corrected probe lookups against closed forms in double precision, and the envmap
// mode reading a probe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/probe/capture.h"
#include "envmap/environment/probe.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

std::shared_ptr<const EnvironmentMap> sky(int width = 128) {
  return std::make_shared<LatLongMap>(builtin_environment("sky", width));
}

void expect_same_direction(const Vec3& got, const DVec3& expected, const char* what, int k) {
  const DVec3 a = glm::normalize(DVec3(got)), b = glm::normalize(expected);
  // Float arithmetic on coordinates of size ~3 with exit points >= 0.5 from the capture point:
  // ~1e-6; 1e-5 leaves room.
  EXPECT_LT(glm::length(a - b), 1e-5) << what << " sample " << k;
}

TEST(Probe, BoxLookupIsTheDirectionToTheExitPoint) {
  const DVec3 lo(-2, -1, -3), hi(3, 2, 1), at(0.5, 0.25, -1);
  const Probe probe(sky(), Vec3(at), BoxProxy{Vec3(lo), Vec3(hi)});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  for (int k = 0; k < 500; ++k) {
    const DVec3 p = lo + (hi - lo) * DVec3(u(rng), u(rng), u(rng));
    const DVec3 d = glm::normalize(DVec3(s(rng), s(rng), s(rng)));
    // The exit point: the ray's first crossing of one of the six planes ahead of it.
    double t = 1e30;
    for (int a = 0; a < 3; ++a) t = std::min(t, ((d[a] > 0 ? hi[a] : lo[a]) - p[a]) / d[a]);
    const DVec3 exit = p + t * d;
    if (glm::length(exit - at) < 0.5) continue;
    expect_same_direction(probe.lookup_direction(Vec3(p), Vec3(d)), exit - at, "box", k);
  }
  // Outside the box: no correction.
  EXPECT_EQ(probe.lookup_direction({5, 0, 0}, {0, 1, 0}), Vec3(0, 1, 0));
}

TEST(Probe, SphereLookupIsTheDirectionToTheExitPoint) {
  const DVec3 c(1, -0.5, 2), at(1.5, 0, 2.5);
  const double r = 3.0;
  const Probe probe(sky(), Vec3(at), SphereProxy{Vec3(c), float(r)});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> s(-1, 1);
  for (int k = 0; k < 500; ++k) {
    DVec3 p;
    do p = DVec3(s(rng), s(rng), s(rng));
    while (glm::length(p) > 1.0);
    p = c + 0.99 * r * p;
    const DVec3 d = glm::normalize(DVec3(s(rng), s(rng), s(rng)) + DVec3(1e-3));
    // |p + t d - c| = r, the positive root.
    const DVec3 pc = p - c;
    const double b = glm::dot(pc, d), t = -b + std::sqrt(b * b - (glm::dot(pc, pc) - r * r));
    const DVec3 exit = p + t * d;
    if (glm::length(exit - at) < 0.5) continue;
    expect_same_direction(probe.lookup_direction(Vec3(p), Vec3(d)), exit - at, "sphere", k);
  }
  EXPECT_EQ(probe.lookup_direction({10, 0, 0}, {0, 0, 1}), Vec3(0, 0, 1));
  const Probe none(sky(), Vec3(at));
  EXPECT_EQ(none.lookup_direction({0.3f, 0, 0}, {0, 0.6f, 0.8f}), Vec3(0, 0.6f, 0.8f));
}

TEST(Probe, RejectsBadInput) {
  auto expect_message = [](auto make, const char* field) {
    try {
      make();
      FAIL() << "accepted bad " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const float nan = std::nanf("");
  expect_message([] { Probe(nullptr, {0, 0, 0}); }, "map");
  expect_message([&] { Probe(sky(), {nan, 0, 0}); }, "at");
  expect_message([] { Probe(sky(), {0, 0, 0}, BoxProxy{{0, 0, 0}, {1, 0, 1}}); }, "proxy");
  expect_message([&] { Probe(sky(), {0, 0, 0}, BoxProxy{{0, 0, 0}, {1, nan, 1}}); }, "proxy");
  expect_message([] { Probe(sky(), {0, 0, 0}, SphereProxy{{0, 0, 0}, 0.0f}); }, "proxy");
  expect_message([] { parse_parallax("cube"); }, "parallax");
  EXPECT_EQ(parse_parallax("box"), Parallax::Box);
}

TEST(Probe, EnvmapModeReadsTheProbe) {
  Scene scene(sky(256));
  scene.add_sphere({0, 0, 0}, 1.0f, Mirror{});
  const Camera camera = Camera::look_at({0, 0.3f, 4}, {0, 0, 0}, {0, 1, 0}, 40.0f, 32, 32);
  RenderOptions options;
  options.filter = Filter::Nearest;
  options.aovs.add(Aov::ObjectId);
  const RenderResult plain = render(scene, camera, options);
  // The scene's own map as a probe without parallax: the same image, bit for bit.
  options.probe = std::make_shared<Probe>(scene.environment(), Vec3(0, 5, 0));
  const RenderResult same = render(scene, camera, options);
  // A uniform probe: object pixels read it, background pixels still the scene's map.
  options.probe = std::make_shared<Probe>(make_constant_environment(Color(0.5f)), Vec3(0, 5, 0));
  const RenderResult grey = render(scene, camera, options);
  // Other modes refuse a probe rather than ignore it.
  options.mode = Mode::Raytrace;
  EXPECT_THROW(render(scene, camera, options), InvalidArgument);
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      EXPECT_EQ(same.image.rgb(i, j), plain.image.rgb(i, j)) << i << "," << j;
      const bool object = plain.aov(Aov::ObjectId)->at(i, j, 0) >= 0.0f;
      EXPECT_EQ(grey.image.rgb(i, j), object ? Color(0.5f) : plain.image.rgb(i, j)) << i << "," << j;
    }
  }
}

// A mirror sphere off-centre in a room, the probe captured at the room's centre: with the box
// proxy equal to the room, the envmap mode's error against the raytrace mode falls at least
// ten-fold (what remains is the capture's resolution and the walls the sphere hides).
TEST(Probe, BoxParallaxCorrectionFixesAMirrorInARoom) {
  const Vec3 lo(-3, -1, -3), hi(3, 3, 3), centre = 0.5f * (lo + hi);
  // Walls with a checker texture under ambient light only, so the sphere's shadow (which the
  // probe, capturing without objects, cannot see) changes nothing: a black map, and paths cut
  // after the wall (max_depth 2 for the mirror's path, 1 for the capture), so the walls are not
  // lit by the map or by each other either (Phong is lit by the environment, and inter-reflects).
  Scene scene(std::make_shared<LatLongMap>(Image(16, 8, 3)));
  auto checker = std::make_shared<Image>(8, 8, 3);
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 8; ++i)
      checker->set_rgb(i, j, (i + j) % 2 ? Color(0.9f, 0.8f, 0.2f) : Color(0.1f, 0.3f, 0.6f));
  }
  Phong walls;
  walls.color = Color(1.0f);
  walls.texture = checker;
  walls.mapping = SurfaceMapping::Cubic;
  scene.add_box(lo, hi, walls, Role::Environment);
  scene.add_sphere({1.6f, 0.2f, -1.2f}, 0.7f, Mirror{});
  Light light;
  light.ambient = Color(1.0f);
  light.diffuse = light.specular = Color(0.0f);
  scene.set_light(light);
  const Camera camera = Camera::look_at({-1, 1.5f, 2.5f}, {1.6f, 0.2f, -1.2f}, {0, 1, 0}, 35.0f, 48, 48);
  RenderOptions options;
  options.filter = Filter::Bilinear;
  options.aovs.add(Aov::ObjectId);
  RenderOptions raytrace_options = options;
  raytrace_options.mode = Mode::Raytrace;
  raytrace_options.max_depth = 2;
  const RenderResult truth = render(scene, camera, raytrace_options);
  RenderOptions capture_options;
  capture_options.max_depth = 1;
  const std::shared_ptr<const EnvironmentMap> cube = capture(scene, centre, 128, true, capture_options);
  auto mean_error = [&](std::shared_ptr<const Probe> probe) {
    options.probe = std::move(probe);
    const RenderResult r = render(scene, camera, options);
    double sum = 0.0;
    int count = 0;
    for (int j = 0; j < 48; ++j) {
      for (int i = 0; i < 48; ++i) {
        if (r.aov(Aov::ObjectId)->at(i, j, 0) != 1.0f) continue;
        ++count;
        for (int k = 0; k < 3; ++k) sum += std::abs(r.image.rgb(i, j)[k] - truth.image.rgb(i, j)[k]) / 3.0;
      }
    }
    EXPECT_GT(count, 300);
    return sum / count;
  };
  const double uncorrected = mean_error(std::make_shared<Probe>(cube, centre));
  const double corrected = mean_error(std::make_shared<Probe>(cube, centre, BoxProxy{lo, hi}));
  EXPECT_LT(corrected * 10.0, uncorrected)
      << "mean error corrected " << corrected << " uncorrected " << uncorrected;
}

}  // namespace
}  // namespace envmap
