// The prefilter's padded cube reader (padded_cube.h) against CubeMap's own seam-aware
// trilinear read, at random directions and lods and at directions on face edges and corners.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "envmap/core/types.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/padded_cube.h"
#include "envmap/environment/sampling.h"

namespace envmap {
namespace {

// Worst |padded - CubeMap| over channels (and the padding channels must read 0).
template <int C>
float compare(const CubeMap& cube, const PaddedCube& padded, const Vec3& d, float lod) {
  float ref[4] = {}, got[4] = {};
  cube.sample_lod_into(d, Filter::Trilinear, lod, ref);
  const CubeCoord<float> c = cube_face_uv(d);
  const auto read = [&](int l, float* o) { padded.bilinear(l, c.face, c.st.x, c.st.y, o); };
  trilinear<4>(lod, padded.levels(), read, got);
  float worst = 0.0f;
  for (int k = 0; k < 4; ++k) worst = std::fmax(worst, std::fabs(got[k] - (k < C ? ref[k] : 0.0f)));
  return worst;
}

template <int C>
void check_cube(int n) {
  std::mt19937 rng(7 + n);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  FloatBuffer texels(6 * std::size_t(n) * std::size_t(n) * C);
  for (float& v : texels) v = unit(rng);
  const CubeMap cube(n, C, texels);
  cube.build_mip_levels();
  const PaddedCube padded(cube);
  ASSERT_EQ(padded.levels(), cube.mip_levels());
  const float top = float(cube.mip_levels() - 1);
  std::normal_distribution<float> normal;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 d = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    EXPECT_LE(compare<C>(cube, padded, d, unit(rng) * top), 1e-6f)
        << "direction " << d.x << ' ' << d.y << ' ' << d.z;
  }
  // On and just inside/outside every edge and corner of every face (st beyond [0, 1] extends the
  // face's plane into the neighbour's), at every level and between levels.
  const float offsets[] = {-1e-3f, -1e-6f, 0.0f, 1e-6f, 1e-3f};
  for (int face = 0; face < 6; ++face) {
    for (float e : offsets) {
      for (float along : {0.0f, 0.013f, 0.5f, 0.77f, 1.0f}) {
        for (const Vec2 st : {Vec2(e, along), Vec2(1.0f + e, along), Vec2(along, e), Vec2(along, 1.0f + e),
                              Vec2(e, e), Vec2(1.0f + e, 1.0f - e)}) {
          const Vec3 d = glm::normalize(cube_point(face, st));
          for (float lod = 0.0f; lod <= top; lod += 0.5f) {
            EXPECT_LE(compare<C>(cube, padded, d, lod), 1e-6f)
                << "face " << face << " st " << st.x << ' ' << st.y << " lod " << lod;
          }
        }
      }
    }
  }
}

TEST(PaddedCube, EqualsCubeMapTrilinearRgb) { check_cube<3>(16); }
TEST(PaddedCube, EqualsCubeMapTrilinearOddSizesOneChannel) { check_cube<1>(12); }
TEST(PaddedCube, EqualsCubeMapTrilinearFourChannels) { check_cube<4>(5); }

TEST(PaddedCube, FloorPartsIsFloor) {
  for (float x : {-1.0f, -0.75f, -0.5f, -1e-7f, -0.0f, 0.0f, 1e-7f, 0.5f, 0.9999999f, 1.0f, 7.5f, 255.5f}) {
    int i = 0;
    float f = 0.0f;
    floor_parts(x, i, f);
    EXPECT_EQ(f, std::floor(x)) << x;
    EXPECT_EQ(i, int(std::floor(x))) << x;
  }
}

}  // namespace
}  // namespace envmap
