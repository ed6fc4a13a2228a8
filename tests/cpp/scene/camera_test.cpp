// The camera's ray formula (issue 3) against the formula written out independently.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "envmap/core/error.h"
#include "envmap/core/simd_path.h"
#include "envmap/core/transform.h"
#include "envmap/scene/camera.h"

namespace envmap {
namespace {

// Float direction maths on unit vectors: a few ulps of 1.
constexpr float kTol = 1e-6f;

TEST(RenderCamera, PixelRayMatchesClosedFormForAxisAlignedCamera) {
  // Eye on +z looking at the origin, y up: right = +x, up = +y, back = +z exactly.
  const int w = 8, h = 4;
  const float fov = 60.0f;
  const Camera camera = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, fov, w, h);
  const double tan_half = std::tan(fov * kPiD / 360.0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double x = (2.0 * (i + 0.5) / w - 1.0) * tan_half * w / h;
      const double y = (1.0 - 2.0 * (j + 0.5) / h) * tan_half;
      const double len = std::sqrt(x * x + y * y + 1.0);
      const Ray ray = camera.ray(i, j, 0, 1);
      EXPECT_NEAR(ray.direction.x, x / len, kTol) << i << "," << j;
      EXPECT_NEAR(ray.direction.y, y / len, kTol) << i << "," << j;
      EXPECT_NEAR(ray.direction.z, -1.0 / len, kTol) << i << "," << j;
      EXPECT_EQ(ray.origin, Vec3(0, 0, 5));
    }
  }
}

TEST(RenderCamera, FrameIsRightHandedOrthonormalAndCentreLooksAtTarget) {
  const Vec3 eye(1, 2, 3), target(-2, 0.5f, 1);
  const Camera camera = Camera::look_at(eye, target, {0, 1, 0}, 40.0f, 31, 17);
  EXPECT_NEAR(glm::dot(camera.right(), camera.true_up()), 0.0f, kTol);
  EXPECT_NEAR(glm::dot(camera.right(), camera.back()), 0.0f, kTol);
  EXPECT_NEAR(glm::length(glm::cross(camera.right(), camera.true_up()) - camera.back()), 0.0f, kTol);
  // Odd sizes: the centre pixel's centre is the image centre, which looks at the target.
  const Ray centre = camera.ray(15, 8, 0, 1);
  const Vec3 expected = glm::normalize(target - eye);
  EXPECT_NEAR(glm::length(centre.direction - expected), 0.0f, kTol);
  // eye_from_world: the eye to the origin, the target onto -z at its distance.
  const Vec3 t = transform_point(camera.eye_from_world(), target);
  EXPECT_NEAR(glm::length(t - Vec3(0, 0, -glm::length(target - eye))), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(transform_point(camera.eye_from_world(), eye)), 0.0f, 1e-5f);
}

TEST(RenderCamera, SamplePatternIsStratifiedAndCentredAtOneSample) {
  EXPECT_EQ(Camera::sample_offset(0, 1), Vec2(0.5f, 0.5f));
  const int spp = 16;
  for (int k = 0; k < spp; ++k) {
    const Vec2 o = Camera::sample_offset(k, spp);
    EXPECT_GE(o.x, 0.0f);
    EXPECT_LT(o.x, 1.0f);
    EXPECT_GE(o.y, 0.0f);
    EXPECT_LT(o.y, 1.0f);
    // One sample per column stratum and (a base-2 net) one per row stratum.
    EXPECT_EQ(int(o.x * spp), k);
    int same_row = 0;
    for (int m = 0; m < spp; ++m) same_row += int(Camera::sample_offset(m, spp).y * spp) == int(o.y * spp);
    EXPECT_EQ(same_row, 1) << k;
  }
}

// The vectorised row of directions is ray_at's bits, lane by lane, on both paths and for runs
// that leave partial vectors (the tile loop's ray generation).
TEST(RenderCamera, RowDirectionsAreRayAtBitForBit) {
  const Camera camera = Camera::look_at({0.3f, 1.7f, 4.9f}, {-0.2f, 0.4f, 0.1f}, {0.1f, 1.0f, 0.0f}, 37.0f, 641, 379);
  for (const SimdPath path : {SimdPath::Baseline, SimdPath::Avx2}) {
    for (const float offset : {0.5f, 0.125f, 0.96875f}) {
      for (const int x0 : {0, 13, 624}) {
        const std::size_t count = x0 == 624 ? 17 : 16;  // to the last column; a partial vector
        for (const int y : {0, 190, 378}) {
          float dx[17], dy[17], dz[17];
          const float py = float(y) + 0.3f;
          camera.row_directions(x0, offset, py, count, dx, dy, dz, path);
          for (std::size_t k = 0; k < count; ++k) {
            const Ray ray = camera.ray_at(float(x0 + int(k)) + offset, py);
            EXPECT_EQ(Vec3(dx[k], dy[k], dz[k]), ray.direction) << "x " << x0 + int(k) << " y " << y;
          }
        }
      }
    }
  }
}

TEST(RenderCamera, PixelSpreadAngleIsOnePixelAtTheCentre) {
  const Camera camera = Camera::look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0f, 100, 100);
  // tan(45 deg) = 1: the image plane at distance 1 is 2 units tall; one pixel 0.02.
  EXPECT_NEAR(camera.pixel_spread_angle(), 2.0 * std::atan(0.01), 1e-7);
}

TEST(RenderCamera, RejectsBadArguments) {
  const Vec3 e(0, 0, 5), t(0), up(0, 1, 0);
  EXPECT_THROW(Camera::look_at(e, t, up, 0.0f, 8, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, up, 180.0f, 8, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, up, NAN, 8, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, up, 45.0f, 0, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, up, 45.0f, 8, -1), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, e, up, 45.0f, 8, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, Vec3(0), 45.0f, 8, 8), InvalidArgument);
  EXPECT_THROW(Camera::look_at(e, t, Vec3(0, 0, 1), 45.0f, 8, 8), InvalidArgument);
  try {
    Camera::look_at(e, t, up, 200.0f, 8, 8);
    FAIL();
  } catch (const InvalidArgument& error) {
    EXPECT_NE(std::string(error.what()).find("200"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace envmap
