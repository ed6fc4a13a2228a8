// The shading core (material/shading.h) against closed forms computed here: directions from
// the angles in a plane (n = +y), Fresnel in its sine/tangent textbook form, the ray-cone rule
// with numbers, and the fixed-function outputs field by field.
#include "envmap/material/shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "envmap/core/types.h"
#include "envmap/image/image.h"

#include "reference/optics_reference.h"

namespace envmap {
namespace {

constexpr float kTol = 2e-6f;  // float rounding of a few operations on unit vectors

// The incident direction at angle theta to -n for n = +y, in the x-y plane.
Vec3 incident_at(double theta) { return Vec3(float(std::sin(theta)), float(-std::cos(theta)), 0.0f); }

using reference::textbook_fresnel;

void expect_vec_near(const Vec3& a, const Vec3& b, float tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

const ShadingFrame kUp{Vec3(0.0f, 1.0f, 0.0f), true, 0.0f};

TEST(ShadingSpread, RuleValues) {
  const RayCone cone{0.5f, 0.01f};
  EXPECT_FLOAT_EQ(reflected_spread(cone, 2.0f), 0.01f + 2.0f);    // a + 2 k w = 0.01 + 2 * 2 * 0.5
  EXPECT_FLOAT_EQ(refracted_spread(cone, 0.5f, 2.0f), 0.51f);     // a + |1 - 0.5| * 2 * 0.5
  EXPECT_FLOAT_EQ(refracted_spread(cone, 1.5f, 4.0f), 1.01f);     // |1 - eta| = 0.5 for eta > 1 too
  EXPECT_FLOAT_EQ(refracted_spread(cone, 1.0f, 10.0f), 0.01f);    // no interface, no widening
  EXPECT_FLOAT_EQ(reflected_spread(cone, 0.0f), 0.01f);           // flat: the spread is kept
  EXPECT_FLOAT_EQ(reflected_spread({0.0f, 0.3f}, 7.0f), 0.3f);    // zero width: nothing to widen
}

TEST(ShadingMirror, ReflectsWithEqualAnglesAndItsTint) {
  const Mirror mirror{Color(0.9f, 0.5f, 0.25f)};
  const RayCone cone{0.25f, 0.002f};
  ShadingFrame frame = kUp;
  frame.curvature = 4.0f;
  for (double theta : {0.0, 0.3, 1.0, 1.5}) {
    const Interaction in = interact(mirror, frame, incident_at(theta), cone);
    ASSERT_EQ(in.lobe_count, 1);
    const Lobe& lobe = in.lobes[0];
    EXPECT_EQ(lobe.kind, LobeKind::Reflection);
    // Same angle on the other side of the normal, same plane.
    const Vec3 expected(float(std::sin(theta)), float(std::cos(theta)), 0.0f);
    expect_vec_near(lobe.direction, expected, kTol, "reflected direction");
    expect_vec_near(in.direction, expected, kTol, "AOV direction");
    expect_vec_near(lobe.weight(), mirror.tint, 0.0f, "weight = tint");
    EXPECT_FLOAT_EQ(lobe.spread, 0.002f + 2.0f * 4.0f * 0.25f);
    EXPECT_FALSE(in.tir);
    EXPECT_FALSE(in.lit);
    expect_vec_near(in.emission, Color(0.0f), 0.0f, "no emission");
  }
}

TEST(ShadingGlass, FresnelWeightsAreTheTextbookOnesAndSumToOne) {
  const Glass glass{1.5f, Color(0.2f, 0.6f, 1.0f), Color(0.0f)};
  const RayCone cone{0.5f, 0.01f};
  ShadingFrame frame = kUp;
  frame.curvature = 2.0f;
  for (double theta = 0.0; theta < 0.5 * kPiD - 0.01; theta += 0.05) {
    const Interaction in = interact(glass, frame, incident_at(theta), cone);
    ASSERT_EQ(in.lobe_count, 2) << theta;
    EXPECT_FALSE(in.tir);
    const Lobe& r = in.lobes[0];
    const Lobe& t = in.lobes[1];
    EXPECT_EQ(r.kind, LobeKind::Reflection);
    EXPECT_EQ(t.kind, LobeKind::Transmission);
    const double f = textbook_fresnel(theta, 1.0, 1.5);
    EXPECT_NEAR(r.fresnel, f, 1e-6) << theta;
    EXPECT_NEAR(t.fresnel, 1.0 - f, 1e-6) << theta;
    EXPECT_NEAR(r.fresnel + t.fresnel, 1.0f, 1e-7f) << theta;
    // Reflection untinted, transmission tinted.
    expect_vec_near(r.weight(), Color(r.fresnel), 0.0f, "reflected weight");
    expect_vec_near(t.weight(), t.fresnel * glass.tint, 1e-7f, "transmitted weight");
    // Snell: sin theta_t = sin theta_i / 1.5, going on downwards.
    const double theta_t = std::asin(std::sin(theta) / 1.5);
    expect_vec_near(t.direction, Vec3(float(std::sin(theta_t)), float(-std::cos(theta_t)), 0.0f), kTol,
                    "refracted direction");
    expect_vec_near(in.direction, t.direction, 0.0f, "AOV = refracted");
    expect_vec_near(r.direction, Vec3(float(std::sin(theta)), float(std::cos(theta)), 0.0f), kTol,
                    "reflected direction");
    EXPECT_FLOAT_EQ(r.spread, 0.01f + 2.0f * 2.0f * 0.5f);
    EXPECT_FLOAT_EQ(t.spread, 0.01f + float(1.0 - 1.0 / 1.5) * 2.0f * 0.5f);
  }
}

TEST(ShadingGlass, BeyondTheCriticalAngleOneLobeOfWeightOne) {
  const Glass glass{1.5f, Color(0.5f), Color(0.0f)};
  ShadingFrame inside = kUp;  // leaving the glass: n1 = 1.5, n2 = 1
  inside.front_face = false;
  const double critical = std::asin(1.0 / 1.5);
  for (double theta : {critical + 0.01, 1.0, 1.5}) {
    const Interaction in = interact(glass, inside, incident_at(theta), RayCone{});
    EXPECT_TRUE(in.tir) << theta;
    ASSERT_EQ(in.lobe_count, 1) << theta;
    EXPECT_EQ(in.lobes[0].kind, LobeKind::Reflection);
    expect_vec_near(in.lobes[0].weight(), Color(1.0f), 0.0f, "TIR weight");
    const Vec3 mirrored(float(std::sin(theta)), float(std::cos(theta)), 0.0f);
    expect_vec_near(in.direction, mirrored, kTol, "AOV = reflected under TIR");
  }
  // Just inside the critical angle both lobes exist, with the textbook split.
  const double theta = critical - 0.02;
  const Interaction in = interact(glass, inside, incident_at(theta), RayCone{});
  EXPECT_FALSE(in.tir);
  ASSERT_EQ(in.lobe_count, 2);
  EXPECT_NEAR(in.lobes[0].fresnel, textbook_fresnel(theta, 1.5, 1.0), 1e-5);
}

TEST(ShadingGlass, TintRuleOnBackFaces) {
  const Glass glass{1.5f, Color(0.25f, 0.5f, 0.75f), Color(0.0f)};
  ShadingFrame inside = kUp;
  inside.front_face = false;
  const Vec3 d = incident_at(0.2);
  const Interaction every = interact(glass, inside, d, RayCone{}, GlassTint::EveryInterface);
  const Interaction entering = interact(glass, inside, d, RayCone{}, GlassTint::Entering);
  ASSERT_EQ(every.lobe_count, 2);
  ASSERT_EQ(entering.lobe_count, 2);
  expect_vec_near(every.lobes[1].tint, glass.tint, 0.0f, "envmap mode: tinted leaving");
  expect_vec_near(entering.lobes[1].tint, Color(1.0f), 0.0f, "raytrace: untinted leaving");
  const Interaction front = interact(glass, kUp, d, RayCone{}, GlassTint::Entering);
  expect_vec_near(front.lobes[1].tint, glass.tint, 0.0f, "raytrace: tinted entering");
}

TEST(ShadingSurfaces, EmissiveDiffuseAndPhong) {
  const Vec3 d = incident_at(0.4);
  const Interaction e = interact(Emissive{Color(3.0f, 2.0f, 1.0f)}, kUp, d, RayCone{});
  EXPECT_EQ(e.lobe_count, 0);
  EXPECT_FALSE(e.lit);
  expect_vec_near(e.emission, Color(3.0f, 2.0f, 1.0f), 0.0f, "emission");

  const Interaction diffuse = interact(Diffuse{Color(0.1f, 0.2f, 0.3f)}, kUp, d, RayCone{});
  EXPECT_EQ(diffuse.lobe_count, 0);
  EXPECT_TRUE(diffuse.lit);
  expect_vec_near(diffuse.lit->surface.ambient_diffuse, Color(0.1f, 0.2f, 0.3f), 0.0f, "diffuse Kd");
  expect_vec_near(diffuse.lit->surface.specular, Color(0.0f), 0.0f, "diffuse Ks");
  EXPECT_EQ(diffuse.lit->texture.source, TextureStage::Source::None);
  expect_vec_near(diffuse.direction, Color(0.0f), 0.0f, "no AOV direction");

  Phong phong;
  phong.color = Color(0.4f, 0.5f, 0.6f);
  phong.specular = Color(0.7f);
  phong.shininess = 12.0f;
  const Interaction plain = interact(phong, kUp, d, RayCone{});
  EXPECT_TRUE(plain.lit);
  EXPECT_EQ(plain.lobe_count, 0);
  EXPECT_FLOAT_EQ(plain.lit->surface.shininess, 12.0f);
  expect_vec_near(plain.lit->surface.specular, Color(0.7f), 0.0f, "phong Ks");
  EXPECT_EQ(plain.lit->texture.source, TextureStage::Source::None);
  const Color lit(0.5f, 0.25f, 1.0f);
  expect_vec_near(texture_stage(plain.lit->texture, lit, Vec4(0.0f)), lit, 0.0f, "untextured = lit");

  phong.texgen = TexGen::Reflection;  // reads the environment along the reflection, not a lobe
  phong.texenv = TexEnv::Modulate;
  ShadingFrame curved = kUp;
  curved.curvature = 1.0f;
  const Interaction reflection = interact(phong, curved, d, RayCone{0.5f, 0.1f});
  EXPECT_EQ(reflection.lobe_count, 0);
  EXPECT_EQ(reflection.lit->texture.source, TextureStage::Source::Environment);
  const Vec3 mirrored(float(std::sin(0.4)), float(std::cos(0.4)), 0.0f);
  expect_vec_near(reflection.lit->texture.direction, mirrored, kTol, "texgen reflection direction");
  expect_vec_near(reflection.direction, mirrored, kTol, "AOV direction");
  EXPECT_FLOAT_EQ(reflection.lit->texture.spread, 1.1f);
  const Vec4 env(2.0f, 0.5f, 0.25f, 1.0f);
  expect_vec_near(texture_stage(reflection.lit->texture, lit, env), Color(1.0f, 0.125f, 0.25f), 0.0f, "modulate");

  phong.texgen = TexGen::Sphere;
  phong.texture = std::make_shared<const Image>(2, 2, 3);
  phong.texenv = TexEnv::Decal;
  const Interaction sphere = interact(phong, kUp, d, RayCone{});
  EXPECT_EQ(sphere.lit->texture.source, TextureStage::Source::Image);
  EXPECT_TRUE(sphere.lit->texture.sphere_map);
  EXPECT_FALSE(sphere.lit->texture.repeat);
  EXPECT_EQ(sphere.lit->texture.image, phong.texture.get());
  // Decal: Cf (1 - At) + Ct At.
  const Vec4 texel(1.0f, 0.0f, 0.5f, 0.25f);
  expect_vec_near(texture_stage(sphere.lit->texture, lit, texel),
                  Color(0.5f * 0.75f + 0.25f, 0.25f * 0.75f, 1.0f * 0.75f + 0.125f), 1e-7f, "decal");

  phong.texgen = TexGen::None;
  phong.mapping = SurfaceMapping::Cubic;
  phong.texenv = TexEnv::Blend;
  phong.blend_color = Color(0.0f, 1.0f, 0.0f);
  EXPECT_TRUE(uses_surface_mapping(phong));
  const Interaction mapped = interact(phong, kUp, d, RayCone{});
  EXPECT_FALSE(mapped.lit->texture.sphere_map);
  EXPECT_TRUE(mapped.lit->texture.repeat);
  EXPECT_EQ(mapped.lit->texture.mapping, SurfaceMapping::Cubic);
  // Blend: Cf (1 - Ct) + Cc Ct.
  expect_vec_near(texture_stage(mapped.lit->texture, lit, texel), Color(0.0f, 0.25f, 0.5f), 1e-7f, "blend");
  EXPECT_FALSE(uses_surface_mapping(Diffuse{}));
}

}  // namespace
}  // namespace envmap
