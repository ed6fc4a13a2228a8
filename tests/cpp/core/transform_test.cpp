// core/transform.h against glRotate's published matrix and the OpenGL matrix-stack order.
#include "envmap/core/transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace envmap {
namespace {

// The matrix from the glRotate reference page, written out row by row (row-major, as printed).
void gl_rotate_reference(double angle_degrees, double x, double y, double z, double out[3][3]) {
  const double len = std::sqrt(x * x + y * y + z * z);
  x /= len, y /= len, z /= len;
  const double c = std::cos(angle_degrees * kPiD / 180.0), s = std::sin(angle_degrees * kPiD / 180.0);
  const double m[3][3] = {{x * x * (1 - c) + c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s},
                          {y * x * (1 - c) + z * s, y * y * (1 - c) + c, y * z * (1 - c) - x * s},
                          {x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z * (1 - c) + c}};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out[r][k] = m[r][k];
}

TEST(TransformTest, RotateIsGlRotatesPublishedMatrix) {
  const double cases[][4] = {{90, 0, 0, 1},     {-30, 1, 0, 0}, {45, 0, 2, 0},
                             {123.4, 1, -2, 3}, {0, 1, 1, 1},   {360, 0, 1, 0}};
  for (const auto& k : cases) {
    double ref[3][3];
    gl_rotate_reference(k[0], k[1], k[2], k[3], ref);
    const glm::dmat4 m = rotate(k[0], DVec3(k[1], k[2], k[3]));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(m[c][r], ref[r][c], 1e-15) << "angle " << k[0] << " row " << r << " col " << c;
      EXPECT_EQ(m[3][r], 0.0);
      EXPECT_EQ(m[r][3], 0.0);
    }
    EXPECT_EQ(m[3][3], 1.0);
  }
}

TEST(TransformTest, RotationsAreCounterClockwiseAboutTheAxis) {
  // float: products of cos(90°) ~ 6e-17 rounding; 1e-6 is many ulps of 1.
  EXPECT_NEAR(glm::length(transform_point(rotate(90.0, Vec3(0, 0, 1)), Vec3(1, 0, 0)) - Vec3(0, 1, 0)), 0.0f,
              1e-6f);
  EXPECT_NEAR(glm::length(transform_point(rotate(90.0, Vec3(1, 0, 0)), Vec3(0, 1, 0)) - Vec3(0, 0, 1)), 0.0f,
              1e-6f);
  EXPECT_NEAR(glm::length(transform_point(rotate(90.0, Vec3(0, 1, 0)), Vec3(0, 0, 1)) - Vec3(1, 0, 0)), 0.0f,
              1e-6f);
}

TEST(TransformTest, TranslateRotateScaleComposeLikeTheMatrixStack) {
  // glTranslate(t); glRotate(a, axis); glScale(s); then a vertex p becomes T(R(S p)).
  const DVec3 t(1, 2, 3), s(2, 0.5, -1), axis(0.3, 1, -0.2), p(0.7, -1.1, 0.4);
  const glm::dmat4 m = translate(t) * rotate(37.0, axis) * scale(s);
  const DVec3 expected = t + DVec3(rotate(37.0, axis) * glm::dvec4(s * p, 0.0));
  EXPECT_NEAR(glm::length(transform_point(m, p) - expected), 0.0, 1e-14);
  EXPECT_EQ(transform_point(translate(t), p), p + t);
  EXPECT_EQ(transform_vector(translate(t), p), p);
  EXPECT_EQ(transform_point(scale(s), p), s * p);
}

TEST(TransformTest, BadArgumentsThrowWithTheValues) {
  EXPECT_THROW(rotate(10.0, Vec3(0.0f)), InvalidArgument);
  EXPECT_THROW(rotate(NAN, Vec3(1, 0, 0)), InvalidArgument);
  EXPECT_THROW(normal_matrix(scale(Vec3(1, 0, 1))), InvalidArgument);
  try {
    rotate(10.0, Vec3(0.0f));
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("axis (0, 0, 0)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace envmap
