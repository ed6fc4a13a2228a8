// compare(): statistics against hand-computed values, and the labels and errors of the
// simplest scenes (one convex mirror sphere: nothing but AGREE, no error; two spheres: INTER
// exactly where a double-precision reflected ray hits the other sphere).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/compare/compare.h"

namespace envmap {
namespace {

// A lat-long map whose texels all differ (a smooth ramp in each channel), so any wrong lookup shows.
std::shared_ptr<const EnvironmentMap> ramp_map() {
  Image image(64, 32, 3);
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 64; ++i)
      image.set_rgb(i, j, Color(i / 64.0f, j / 32.0f, 0.25f + 0.5f * ((i + j) % 2)));
  }
  return std::make_shared<LatLongMap>(std::move(image));
}

TEST(CompareStats, MatchHandComputedValues) {
  const std::vector<float> error = {0.5f, 0.125f, 0.375f, 0.0f, 0.25f};
  const std::vector<std::uint8_t> labels = {0, 1, 1, 3, 1};
  const auto stats = label_stats(error, labels);
  EXPECT_EQ(stats[0].pixels, 1u);
  EXPECT_EQ(stats[0].fraction, 0.0);  // Background is not an object pixel
  EXPECT_EQ(stats[0].mean_error, 0.5);
  EXPECT_EQ(stats[1].pixels, 3u);
  EXPECT_DOUBLE_EQ(stats[1].fraction, 0.75);
  EXPECT_DOUBLE_EQ(stats[1].mean_error, 0.25);
  EXPECT_EQ(stats[1].max_error, 0.375);
  EXPECT_EQ(stats[3].pixels, 1u);
  EXPECT_DOUBLE_EQ(stats[3].fraction, 0.25);
  EXPECT_EQ(stats[2].pixels, 0u);
  EXPECT_EQ(stats[2].mean_error, 0.0);
  EXPECT_THROW(label_stats({0.0f}, {0, 1}), InvalidArgument);
  EXPECT_THROW(label_stats({0.0f}, {std::uint8_t(kLabelCount)}), InvalidArgument);
}

TEST(CompareOptions, SetModesAndAovsAndDropTheProbeForTheRaytracer) {
  RenderOptions options;
  options.mode = Mode::FixedFunction;
  options.spp = 3;
  options.max_depth = 5;
  options.probe = std::make_shared<Probe>(ramp_map(), Vec3(0.0f));
  const auto [envmap, raytrace] = comparison_options(options);
  EXPECT_EQ(envmap.mode, Mode::EnvMap);
  EXPECT_TRUE(envmap.aovs.empty());
  EXPECT_EQ(envmap.probe, options.probe);
  EXPECT_EQ(raytrace.mode, Mode::Raytrace);
  EXPECT_TRUE(raytrace.aovs.contains(Aov::Label) && raytrace.aovs.contains(Aov::Flags));
  EXPECT_EQ(raytrace.probe, nullptr);
  EXPECT_EQ(envmap.spp, 3);
  EXPECT_EQ(raytrace.spp, 3);
  EXPECT_EQ(raytrace.max_depth, 5);
  options.max_depth = 0;
  EXPECT_THROW(comparison_options(options), InvalidArgument);
  const Scene scene(ramp_map());
  const Camera camera = Camera::look_at(Vec3(0, 0, 5), Vec3(0.0f), Vec3(0, 1, 0), 40.0f, 2, 2);
  EXPECT_THROW(compare_renders(RenderResult{Image(2, 2, 3), {}, {}}, RenderResult{Image(2, 2, 3), {}, {}}, scene,
                               camera, RenderOptions{}),
               InvalidArgument);
}

// Unit primary direction of pixel (i, j), camera at `eye` looking at the origin, up +y (double).
DVec3 primary(const Camera& c, int i, int j) {
  const double th = std::tan(double(c.fov_y_degrees()) * kPiD / 360.0);
  const double x = (2.0 * (i + 0.5) / c.width() - 1.0) * th * c.width() / c.height();
  const double y = (1.0 - 2.0 * (j + 0.5) / c.height()) * th;
  return glm::normalize(x * DVec3(c.right()) + y * DVec3(c.true_up()) - DVec3(c.back()));
}

// Nearest distance t > 1e-9 along o + t d to the sphere, or a negative value on a miss.
double sphere_t(const DVec3& o, const DVec3& d, const DVec3& c, double r) {
  const DVec3 oc = o - c;
  const double b = glm::dot(d, oc), disc = b * b - (glm::dot(oc, oc) - r * r);
  if (disc <= 0) return -1;
  const double t = -b - std::sqrt(disc);
  return t > 1e-9 ? t : -1;
}

TEST(Compare, ConvexMirrorSphereAgreesEverywhereWithZeroError) {
  Scene scene(ramp_map());
  scene.add_sphere({0.1f, -0.05f, 0.0f}, 1.0f, Mirror{});
  const Camera camera = Camera::look_at({0, 0.5f, 4}, {0, 0, 0}, {0, 1, 0}, 40.0f, 48, 40);
  RenderOptions options;
  options.filter = Filter::Bilinear;
  const Comparison c = compare(scene, camera, options);
  ASSERT_EQ(c.labels.size(), 48u * 40u);
  EXPECT_GT(c.object_pixels, 300u);
  EXPECT_EQ(c.stats[std::size_t(Label::Agree)].pixels, c.object_pixels);
  EXPECT_DOUBLE_EQ(c.stats[std::size_t(Label::Agree)].fraction, 1.0);
  for (std::size_t p = 0; p < c.labels.size(); ++p) {
    EXPECT_EQ(c.flags[p], 0u) << "pixel " << p;
    // Both modes reflect the same hit and read the map alike; float rounding of the direction
    // moves a bilinear lookup by ~1e-5 texel of a ramp stepping <= 0.5 per texel.
    EXPECT_LE(c.error.data()[p], 1e-5f) << "pixel " << p;
  }
}

TEST(Compare, TwoMirrorSpheresInterWhereTheReflectedRayHitsTheOther) {
  const DVec3 centers[2] = {{-1.05, 0.0, 0.0}, {1.05, -0.2, -0.3}};
  Scene scene(ramp_map());
  for (const DVec3& c : centers) scene.add_sphere(Vec3(c), 1.0f, Mirror{});
  const Camera camera = Camera::look_at({0.4f, 1.2f, 5.5f}, {0, 0, 0}, {0, 1, 0}, 40.0f, 96, 72);
  const Comparison c = compare(scene, camera, RenderOptions{});
  const DVec3 eye(camera.eye());
  std::size_t objects = 0, inter = 0, wrong = 0;
  for (int j = 0; j < camera.height(); ++j) {
    for (int i = 0; i < camera.width(); ++i) {
      const DVec3 d = primary(camera, i, j);
      const double t0 = sphere_t(eye, d, centers[0], 1.0), t1 = sphere_t(eye, d, centers[1], 1.0);
      Label want = Label::Background;
      if (t0 > 0 || t1 > 0) {
        const int k = t1 < 0 || (t0 > 0 && t0 < t1) ? 0 : 1;
        const DVec3 p = eye + (k == 0 ? t0 : t1) * d, n = glm::normalize(p - centers[k]);
        const DVec3 r = d - 2.0 * glm::dot(n, d) * n;
        want = sphere_t(p, r, centers[1 - k], 1.0) > 0 ? Label::Inter : Label::Agree;
        ++objects;
        inter += want == Label::Inter;
      }
      wrong += c.labels[std::size_t(j * camera.width() + i)] != std::uint8_t(want);
    }
  }
  EXPECT_GT(inter, objects / 20) << "the scene must show inter-reflection";
  // Pixel-centre rays grazing a silhouette may go either way in float: allow 0.5%.
  EXPECT_LE(wrong, objects / 200) << wrong << " of " << objects << " object pixels mislabelled";
  EXPECT_EQ(c.stats[std::size_t(Label::Inter)].pixels + c.stats[std::size_t(Label::Agree)].pixels,
            c.object_pixels);
  EXPECT_GT(c.stats[std::size_t(Label::Inter)].mean_error,
            10.0 * c.stats[std::size_t(Label::Agree)].mean_error + 1e-3);
}

}  // namespace
}  // namespace envmap
