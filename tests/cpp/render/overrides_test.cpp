// apply(RenderOverrides): the one place envmap-render and `envmap render` apply their flags.
#include <gtest/gtest.h>

#include "envmap/core/error.h"
#include "envmap/render/options.h"
#include "envmap/render/overrides.h"
#include "envmap/scene/camera.h"

namespace envmap {
namespace {

Camera file_camera() { return Camera::look_at(Vec3(0, 1, 5), Vec3(0), Vec3(0, 1, 0), 40.0f, 64, 48); }

RenderOptions file_options() {
  RenderOptions options;
  options.mode = Mode::Raytrace;
  options.spp = 4;
  options.max_depth = 3;
  options.aovs.add(Aov::Depth);
  return options;
}

TEST(RenderOverrides, NothingSetKeepsTheFile) {
  Camera camera = file_camera();
  RenderOptions options = file_options();
  apply(RenderOverrides{}, camera, options, nullptr);
  EXPECT_EQ(options.mode, Mode::Raytrace);
  EXPECT_EQ(options.spp, 4);
  EXPECT_EQ(options.max_depth, 3);
  EXPECT_EQ(options.aovs.bits(), AovSet().add(Aov::Depth).bits());
  EXPECT_EQ(camera.width(), 64);
  EXPECT_EQ(camera.height(), 48);
}

TEST(RenderOverrides, SetFieldsReplaceAndTheCameraKeepsItsView) {
  Camera camera = file_camera();
  RenderOptions options = file_options();
  RenderOverrides o;
  o.mode = Mode::EnvMap;
  o.filter = Filter::Nearest;
  o.spp = 2;
  o.threads = 1;
  o.max_depth = 7;
  o.aovs = AovSet().add(Aov::Normal);
  o.width = 32;
  apply(o, camera, options, nullptr);
  EXPECT_EQ(options.mode, Mode::EnvMap);
  EXPECT_EQ(options.filter, Filter::Nearest);
  EXPECT_EQ(options.spp, 2);
  EXPECT_EQ(options.threads, 1);
  EXPECT_EQ(options.max_depth, 7);
  EXPECT_EQ(options.aovs.bits(), AovSet().add(Aov::Normal).bits());
  EXPECT_EQ(camera.width(), 32);
  EXPECT_EQ(camera.height(), 48);
  EXPECT_EQ(camera.eye(), file_camera().eye());
  EXPECT_EQ(camera.target(), file_camera().target());
  EXPECT_FLOAT_EQ(camera.fov_y_degrees(), 40.0f);
  EXPECT_EQ(options.probe, nullptr);
}

TEST(RenderOverrides, ValidatesTheResult) {
  Camera camera = file_camera();
  RenderOptions options = file_options();
  RenderOverrides o;
  o.spp = 0;
  EXPECT_THROW(apply(o, camera, options, nullptr), InvalidArgument);
  o.spp.reset();
  o.mode = Mode::EnvMap;  // the file's label-free AOVs stay valid; a raytrace-only AOV would not
  o.aovs = AovSet().add(Aov::Label);
  EXPECT_THROW(apply(o, camera, options, nullptr), InvalidArgument);
}

}  // namespace
}  // namespace envmap
