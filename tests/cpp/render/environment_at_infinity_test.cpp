// RenderOptions::environment_at_infinity (the reference of the comparison's error
// decomposition) and the LOBE label of rough primary hits (path_label.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/render/path_label.h"
#include "envmap/render/render.h"

namespace envmap {
namespace {

std::shared_ptr<const EnvironmentMap> sky() { return std::make_shared<LatLongMap>(builtin_environment("sky", 128)); }

// A closed room: in full ray tracing every reflected ray meets a wall.
Scene room(Material sphere) {
  Scene scene(sky());
  scene.add_box({-4, -2, -4}, {4, 3, 4}, Emissive{Color(0.3f, 0.6f, 0.2f)}, Role::Environment);
  scene.add_sphere({0.5f, 0, -1}, 0.8f, std::move(sphere));
  return scene;
}

const Camera kCamera = Camera::look_at({0, 0.5f, 3}, {0.5f, 0, -1}, {0, 1, 0}, 50.0f, 32, 32);

TEST(EnvironmentAtInfinity, MirrorInAClosedRoomIsTheEnvmapModeExactly) {
  const Scene scene = room(Mirror{Color(0.9f, 0.8f, 1.0f)});
  RenderOptions options;
  options.aovs.add(Aov::ObjectId);
  const RenderResult envmap = render(scene, kCamera, options);
  options.mode = Mode::Raytrace;
  const RenderResult full = render(scene, kCamera, options);
  options.environment_at_infinity = true;
  const RenderResult reference = render(scene, kCamera, options);
  int sphere = 0, differ = 0;
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      if (envmap.aov(Aov::ObjectId)->at(i, j, 0) != 1.0f) continue;
      ++sphere;
      for (int k = 0; k < 3; ++k) {
        // The same reflected direction, cone and lookup: the walls are never seen.
        ASSERT_EQ(reference.image.rgb(i, j)[k], envmap.image.rgb(i, j)[k]) << i << "," << j;
      }
      differ += reference.image.rgb(i, j) != full.image.rgb(i, j);
    }
  }
  EXPECT_GT(sphere, 100);
  EXPECT_EQ(differ, sphere);  // the full ray tracer sees the emissive walls everywhere
}

TEST(EnvironmentAtInfinity, RoughMirrorIgnoresTheRoomsOcclusion) {
  // A rough mirror in a closed room: the reference's next-event and BSDF samples all read the
  // map, so it equals the same sphere rendered with no room at all.
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.spp = 4;
  options.aovs.add(Aov::ObjectId);
  options.environment_at_infinity = true;
  const RenderResult in_room = render(room(RoughMirror{0.3f, Color(1.0f), false, Color(1.0f), Color(0.0f)}), kCamera, options);
  Scene alone(sky());
  alone.add_sphere({0.5f, 0, -1}, 0.8f, RoughMirror{0.3f, Color(1.0f), false, Color(1.0f), Color(0.0f)});
  const RenderResult open = render(alone, kCamera, options);
  int sphere = 0;
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      // Interior pixels only (at 4 spp a silhouette pixel also sees the wall or the sky).
      if (open.aov(Aov::ObjectId)->at(i, j, 0) != 0.0f) continue;
      bool interior = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          interior = interior && i + di >= 0 && i + di < 32 && j + dj >= 0 && j + dj < 32 &&
                     open.aov(Aov::ObjectId)->at(i + di, j + dj, 0) == 0.0f;
      if (!interior) continue;
      ++sphere;
      EXPECT_EQ(in_room.image.rgb(i, j), open.image.rgb(i, j)) << i << "," << j;
    }
  }
  EXPECT_GT(sphere, 50);
}

TEST(EnvironmentAtInfinity, RejectsOtherModesAndTheLabelAovs) {
  const Scene scene = room(Mirror{});
  RenderOptions options;
  options.environment_at_infinity = true;
  try {
    render(scene, kCamera, options);
    FAIL() << "envmap mode accepted environment_at_infinity";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("environment_at_infinity"), std::string::npos) << e.what();
  }
  options.mode = Mode::Raytrace;
  options.aovs.add(Aov::Flags);
  EXPECT_THROW(render(scene, kCamera, options), InvalidArgument);
}

TEST(LobeLabel, RoughMirrorInARoomIsParallaxWithTheLobeBit) {
  // Every skeleton reflection meets a wall: PARALLAX stays, LOBE's bit is added.
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.aovs.add(Aov::Label).add(Aov::Flags).add(Aov::ObjectId);
  const RenderResult r = render(room(RoughMirror{0.4f, Color(1.0f), false, Color(1.0f), Color(0.0f)}), kCamera, options);
  int sphere = 0;
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      if (r.aov(Aov::ObjectId)->at(i, j, 0) != 1.0f) continue;
      ++sphere;
      EXPECT_EQ(Label(int(r.aov(Aov::Label)->at(i, j, 0))), Label::Parallax) << i << "," << j;
      EXPECT_EQ(std::uint32_t(r.aov(Aov::Flags)->at(i, j, 0)), label_bit(Label::Parallax) | label_bit(Label::Lobe))
          << i << "," << j;
    }
  }
  EXPECT_GT(sphere, 100);
  EXPECT_EQ(kLabelNames.parse("lobe"), Label::Lobe);
  EXPECT_EQ(int(Label::Lobe), 10);
}

}  // namespace
}  // namespace envmap
