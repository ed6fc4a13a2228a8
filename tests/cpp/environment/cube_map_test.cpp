// Cube maps: seamless bilinear filtering across every edge and corner, and per-face mips.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

// A smooth function of direction (three independent channels).
Vec3 smooth(const DVec3& d_in) {
  const DVec3 d = glm::normalize(d_in);
  return Vec3(float(0.5 + 0.5 * d.x), float(0.5 + 0.3 * d.y * d.z + 0.2 * d.x), float(std::exp(d.z - d.y)));
}

// Each texel holds `smooth` at its centre direction.
CubeMap smooth_cube(int n) {
  FloatBuffer data;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 v = smooth(cube_point<double>(f, DVec2((i + 0.5) / n, (j + 0.5) / n)));
        data.insert(data.end(), {v.x, v.y, v.z});
      }
  return CubeMap(n, 3, std::move(data));
}

float max_abs_diff(const float* a, const float* b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// (face, s, t) of the point of `face` nearest to direction d, with (s, t) clamped to [0, 1]:
// for d on an edge of `face` this is that edge point seen from `face`.
DVec2 st_on(int face, const DVec3& d) {
  const DVec3 c = cube_face_sc_tc_ma(face, d);
  return glm::clamp(DVec2((c.x / c.z + 1) / 2, (c.y / c.z + 1) / 2), 0.0, 1.0);
}

TEST(EnvCubeMap, BilinearAgreesOnBothSidesOfEveryEdge) {
  for (int n : {1, 2, 5, 16}) {
    const CubeMap cube = smooth_cube(n);
    const CubeLevel& level = cube.level(0);
    int edges = 0;
    // Every pair of adjacent faces: points on their shared edge, read from each face.
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        if (a / 2 == b / 2) continue;  // opposite faces share no edge
        ++edges;
        for (int k = 0; k <= 40; ++k) {
          // Edge direction: the major axes of both faces at +-1, the third coordinate swept.
          DVec3 d(0.0);
          d[a / 2] = a % 2 ? -1.0 : 1.0;
          d[b / 2] = b % 2 ? -1.0 : 1.0;
          d[3 - a / 2 - b / 2] = -1.0 + 2.0 * k / 40.0;
          const DVec2 sa = st_on(a, d), sb = st_on(b, d);
          float va[3], vb[3];
          level.bilinear<3>(a, float(sa.x), float(sa.y), va);
          level.bilinear<3>(b, float(sb.x), float(sb.y), vb);
          ASSERT_LT(max_abs_diff(va, vb), 1e-5f)
              << "n " << n << " faces " << kCubeFaceNames[a] << "/" << kCubeFaceNames[b] << " k " << k << ": "
              << va[0] << " vs " << vb[0];
        }
      }
    EXPECT_EQ(edges, 12);
  }
}

TEST(EnvCubeMap, CornersReadTheSameFromAllThreeFaces) {
  for (int n : {1, 4, 9}) {
    const CubeMap cube = smooth_cube(n);
    for (int corner = 0; corner < 8; ++corner) {
      const DVec3 d(corner & 1 ? -1 : 1, corner & 2 ? -1 : 1, corner & 4 ? -1 : 1);
      float first[3];
      for (int axis = 0; axis < 3; ++axis) {
        const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
        const DVec2 st = st_on(face, d);
        float v[3];
        cube.level(0).bilinear<3>(face, float(st.x), float(st.y), v);
        if (axis == 0) std::copy(v, v + 3, first);
        EXPECT_LT(max_abs_diff(v, first), 1e-5f)
            << "n " << n << " corner " << corner << " face " << kCubeFaceNames[face];
      }
    }
  }
}

TEST(EnvCubeMap, SampledSmoothFunctionHasNoJumpAtEdges) {
  // Walk great circles that cross edges and corners in tiny steps: the largest step-to-step
  // change where a path crosses from one face to another must not exceed the largest change
  // within faces (a seam would jump by ~ a texel's variation, 100x a step's).
  const int n = 8;
  const CubeMap cube = smooth_cube(n);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  const int steps = 20000;  // 2 pi / 20000 rad per step: ~1/400 texel at n = 8
  for (int path = 0; path < 40; ++path) {
    DVec3 p(g(rng), g(rng), g(rng)), q(g(rng), g(rng), g(rng));
    if (path < 8) p = DVec3(path & 1 ? -1 : 1, path & 2 ? -1 : 1, path & 4 ? -1 : 1);  // through a corner
    p = glm::normalize(p);
    q = glm::normalize(q - p * glm::dot(p, q));
    float within = 0.0f, across = 0.0f;
    Color prev = cube.sample(Vec3(p), Filter::Bilinear);
    int prev_face = cube_face(p);
    for (int k = 1; k <= steps; ++k) {
      const double a = 2.0 * kPiD * k / steps;
      const DVec3 d = std::cos(a) * p + std::sin(a) * q;
      const Color c = cube.sample(Vec3(d), Filter::Bilinear);
      const float jump = std::max({std::abs(c.r - prev.r), std::abs(c.g - prev.g), std::abs(c.b - prev.b)});
      const int face = cube_face(d);
      (face == prev_face ? within : across) = std::max(face == prev_face ? within : across, jump);
      prev = c;
      prev_face = face;
    }
    EXPECT_LE(across, 1.5f * within) << "path " << path << ": across-edge jump " << across << ", within-face "
                                     << within;
  }
}

TEST(EnvCubeMap, MipsArePerFaceBoxAveragesAndConstantStaysConstant) {
  const int n = 6;
  FloatBuffer data(6 * n * n);
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u;
  for (float& v : data) v = u(rng);
  const CubeMap cube(n, 1, data);
  ASSERT_EQ(cube.mip_levels(), 3);  // 6, 3, 1
  EXPECT_EQ(cube.level(1).size(), 3);
  EXPECT_EQ(cube.level(2).size(), 1);
  for (int f = 0; f < 6; ++f) {
    const float* face = data.data() + f * n * n;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const float mean = 0.25f * (face[(2 * j) * n + 2 * i] + face[(2 * j) * n + 2 * i + 1] +
                                    face[(2 * j + 1) * n + 2 * i] + face[(2 * j + 1) * n + 2 * i + 1]);
        EXPECT_NEAR(cube.level(1).texel(f, i, j)[0], mean, 1e-6f);
      }
    double total = 0.0;
    for (int k = 0; k < n * n; ++k) total += face[k];
    EXPECT_NEAR(cube.level(2).texel(f, 0, 0)[0], total / (n * n), 1e-5);  // 3 -> 1 averages all
  }
  const CubeMap constant(5, 2, FloatBuffer(6 * 25 * 2, 0.25f));
  std::normal_distribution<float> g;
  for (int k = 0; k < 300; ++k) {
    const Vec3 d(g(rng), g(rng), g(rng));
    for (float lod = 0.0f; lod <= 3.0f; lod += 0.3f)
      ASSERT_NEAR(constant.sample_lod(d, Filter::Trilinear, lod).r, 0.25f, 1e-6f);
  }
}

TEST(EnvCubeMap, TexelAngleFollowsTheSolidAngleOfTexels) {
  const CubeMap cube(64, 1, FloatBuffer(6 * 64 * 64, 1.0f));
  EXPECT_FLOAT_EQ(cube.texel_angle(), 2.0f / 64.0f);
  EXPECT_NEAR(cube.texel_angle_at(Vec3(0, 0, 1)), 2.0f / 64.0f, 1e-7f);
  // Near a corner: (2/N) / 3^(3/4).
  EXPECT_NEAR(cube.texel_angle_at(Vec3(1, 1, 1.0001f)), 2.0f / 64.0f / std::pow(3.0f, 0.75f), 1e-5f);
  // Sum of squared texel angles over all texels = 4 pi (they are square roots of solid angles).
  double total = 0.0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const double a = cube_texel_angle(64, 2.0 * (i + 0.5) / 64 - 1, 2.0 * (j + 0.5) / 64 - 1);
      total += 6 * a * a;
    }
  EXPECT_NEAR(total, 4 * kPiD, 1e-3);
}

TEST(EnvCubeMap, RejectsMismatchedFaces) {
  std::array<Image, 6> faces;
  for (Image& f : faces) f = Image(4, 4, 3);
  faces[3] = Image(5, 5, 3);
  try {
    CubeMap cube(faces);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("-Y is 5x5x3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CubeMap(4, 3, FloatBuffer(10, 0.0f)), InvalidArgument);
  EXPECT_THROW(CubeMap(4, 5, FloatBuffer(6 * 16 * 5, 0.0f)), InvalidArgument);
}

}  // namespace
}  // namespace envmap
