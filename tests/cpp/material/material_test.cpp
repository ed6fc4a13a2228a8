// Material / role / mode name parsing and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "envmap/core/error.h"
#include "envmap/material/material.h"
#include "envmap/render/options.h"

namespace envmap {
namespace {

std::string error_of(void (*f)()) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(RenderMaterial, NamesRoundTrip) {
  for (Role r : {Role::Object, Role::Environment}) EXPECT_EQ(parse_role(role_name(r)), r);
  for (TexEnv t : {TexEnv::Modulate, TexEnv::Decal, TexEnv::Blend})
    EXPECT_EQ(parse_tex_env(tex_env_name(t)), t);
  for (TexGen t : {TexGen::None, TexGen::Sphere, TexGen::Reflection})
    EXPECT_EQ(parse_tex_gen(tex_gen_name(t)), t);
  for (SurfaceMapping m :
       {SurfaceMapping::UV, SurfaceMapping::Cylindrical, SurfaceMapping::Spherical, SurfaceMapping::Cubic}) {
    EXPECT_EQ(parse_surface_mapping(surface_mapping_name(m)), m);
  }
  for (Mode m : {Mode::EnvMap, Mode::FixedFunction}) EXPECT_EQ(parse_mode(mode_name(m)), m);
  for (int a = 0; a < kAovCount; ++a) EXPECT_EQ(parse_aov(aov_name(Aov(a))), Aov(a));
  EXPECT_EQ(parse_mode("fixed-function"), Mode::FixedFunction);
  EXPECT_EQ(parse_aov("object_id"), Aov::ObjectId);
  EXPECT_STREQ(material_kind(Material(Glass{})), "glass");
}

TEST(RenderMaterial, UnknownNamesListTheValidOnes) {
  // One style for every enum (core/name_table.h): the name, a suggestion if one is near, the list.
  EXPECT_EQ(error_of([] { parse_tex_env("replace"); }),
            "unknown texenv \"replace\"; expected one of \"modulate\", \"decal\", \"blend\"");
  EXPECT_EQ(error_of([] { parse_mode("raytrace!"); }),
            "unknown render mode \"raytrace!\" (did you mean \"raytrace\"?); expected one of \"envmap\", "
            "\"fixed-function\", \"raytrace\", \"compare\"");
  EXPECT_NE(error_of([] { parse_role("wall"); }).find("\"environment\""), std::string::npos);
  EXPECT_NE(error_of([] { parse_aov("albedo"); }).find("\"uv\""), std::string::npos);
  // Case matters, and the suggestion says what was meant.
  EXPECT_NE(error_of([] { parse_tex_gen("Sphere"); }).find("(did you mean \"sphere\"?)"), std::string::npos);
  EXPECT_NE(error_of([] { parse_surface_mapping(""); }).find("\"cubic\""), std::string::npos);
}

TEST(RenderMaterial, ValidationNamesTheField) {
  EXPECT_NO_THROW(validate(Material(Glass{1.5f, Color(1)})));
  const std::string ior = error_of([] { validate(Material(Glass{0.0f, Color(1)}), "objects[2].material"); });
  EXPECT_NE(ior.find("objects[2].material.ior"), std::string::npos) << ior;
  EXPECT_THROW(validate(Material(Glass{NAN, Color(1)})), InvalidArgument);
  EXPECT_THROW(validate(Material(Glass{-1.5f, Color(1)})), InvalidArgument);
  EXPECT_THROW(validate(Material(Mirror{Color(-0.1f, 1, 1)})), InvalidArgument);
  Phong phong;
  phong.shininess = 200.0f;
  EXPECT_THROW(validate(Material(phong)), InvalidArgument);
  phong.shininess = 10.0f;
  phong.texture = std::make_shared<const Image>();
  EXPECT_THROW(validate(Material(phong)), InvalidArgument);
  EXPECT_THROW(validate(Material(Emissive{Color(INFINITY)})), InvalidArgument);
  Light light;
  light.position = Vec3(NAN);
  EXPECT_THROW(validate(light), InvalidArgument);
  RenderOptions options;
  options.spp = 0;
  EXPECT_THROW(validate(options), InvalidArgument);
  options.spp = 1;
  options.threads = -1;
  EXPECT_THROW(validate(options), InvalidArgument);
}

}  // namespace
}  // namespace envmap
