// The Utah teapot reproduced from memory, checked against facts of the classic data set and
// against geometry: counts, the published bounding box, orientation, silhouette.
#include "envmap/geometry/teapot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "envmap/accel/embree_scene.h"

namespace envmap {
namespace {

// y-up mesh coordinates back to the native z-up frame of the data: (x, y, z) -> (x, -z, y).
Vec3 native(const Vec3& p) { return Vec3(p.x, -p.z, p.y); }

TEST(TeapotTest, DataHas32PatchesOver306PointsWithTheFourKnownUnusedOnes) {
  EXPECT_EQ(teapot_patches().size(), 32u);
  EXPECT_EQ(teapot_control_points().size(), 306u);
  std::set<int> used;
  for (const auto& patch : teapot_patches()) {
    for (int k : patch) {
      ASSERT_GE(k, 0);
      ASSERT_LT(k, 306);
      used.insert(k);
    }
  }
  // The classic file lists 306 points of which 302 are referenced (one-based 205, 206, 216, 223 are
  // near-duplicates of the lid's pole).
  EXPECT_EQ(used.size(), 302u);
  for (int unused : {204, 205, 215, 222}) EXPECT_FALSE(used.count(unused)) << unused;
  std::map<TeapotPart, int> parts;
  for (int p = 0; p < 32; ++p) parts[teapot_part(p)]++;
  EXPECT_EQ(parts[TeapotPart::Rim], 4);
  EXPECT_EQ(parts[TeapotPart::Body], 8);
  EXPECT_EQ(parts[TeapotPart::Handle], 4);
  EXPECT_EQ(parts[TeapotPart::Spout], 4);
  EXPECT_EQ(parts[TeapotPart::Lid], 8);
  EXPECT_EQ(parts[TeapotPart::Bottom], 4);
}

TEST(TeapotTest, SurfaceHasThePublishedBoundingBox) {
  // Published: x in [-3.0, 3.434], y in [-2.0, 2.0], z in [0.0, 3.15] (z up). The spout tip's
  // maximum x = 3.43408 is reached at a parameter between samples; level 40 samples within
  // 2e-4 of it (|x''| ~ 1.5, spacing 1/40 -> error <= 1.5 (1/80)^2 / 2).
  const Mesh mesh = make_teapot(40);
  Vec3 lo(1e9f), hi(-1e9f);
  for (const Vec3& p : mesh.positions) lo = glm::min(lo, native(p)), hi = glm::max(hi, native(p));
  EXPECT_NEAR(lo.x, -3.0f, 1e-5f);
  EXPECT_NEAR(hi.x, 3.434f, 5e-4f);
  EXPECT_NEAR(lo.y, -2.0f, 1e-5f);
  EXPECT_NEAR(hi.y, 2.0f, 1e-5f);
  EXPECT_NEAR(lo.z, 0.0f, 1e-6f);
  EXPECT_NEAR(hi.z, 3.15f, 1e-5f);
}

TEST(TeapotTest, OnlyThePoleTrianglesAreDroppedAndNoneAreInverted) {
  for (int level : {2, 5, 13}) {  // level 1 also collapses the spout tip's collinear corners
    std::vector<std::uint8_t> patch_of;
    const Mesh mesh = make_teapot(level, &patch_of);
    validate(mesh, "teapot");
    // 32 patches x 2 level² triangles, less one per pole cell on the 4 lid-top and 4 bottom patches.
    EXPECT_EQ(mesh.triangle_count(), std::size_t(64 * level * level - 8 * level)) << "level " << level;
    ASSERT_EQ(patch_of.size(), mesh.triangle_count());
    std::size_t agree = 0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const IVec3 tri = mesh.triangles[t];
      const Vec3 p0 = mesh.positions[tri.x];
      const Vec3 face = glm::cross(mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0);
      ASSERT_GT(glm::length(face), 0.0f) << "triangle " << t;
      const Vec3 vn = mesh.normals[tri.x] + mesh.normals[tri.y] + mesh.normals[tri.z];
      agree += glm::dot(face, vn) > 0.0f;
    }
    // > 99% must agree. At level 2 two coarse triangles of the spout tip fold against the smooth
    // normals; from level 5 on every triangle agrees (an inverted one would not).
    EXPECT_GT(agree, 0.99 * mesh.triangle_count()) << "level " << level;
    if (level >= 5) {
      EXPECT_EQ(agree, mesh.triangle_count()) << "level " << level;
    }
  }
}

TEST(TeapotTest, NormalsAreUnitAndBodyNormalsPointAwayFromTheAxis) {
  std::vector<std::uint8_t> patch_of;
  const Mesh mesh = make_teapot(16, &patch_of);
  for (const Vec3& n : mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
  int checked = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const TeapotPart part = teapot_part(patch_of[t]);
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      const Vec3 p = mesh.positions[v], n = mesh.normals[v];
      const Vec3 radial = glm::normalize(Vec3(p.x, 0.0f, p.z));
      if (part == TeapotPart::Body) {
        // The body's profile is a graph r(y) with r >= 1.5: its outward normal has a radial part
        // (smallest where the body is steepest: > 0.3 everywhere).
        EXPECT_GT(glm::dot(n, radial), 0.3f) << "triangle " << t;
        ++checked;
      } else if (part == TeapotPart::Bottom && glm::length(Vec2(p.x, p.z)) < 1.4f) {
        EXPECT_LT(n.y, -0.9f) << "triangle " << t;  // the flat base faces down
      } else if (part == TeapotPart::Lid && glm::length(Vec2(p.x, p.z)) < 0.1f && p.y > 3.0f) {
        EXPECT_GT(n.y, 0.99f) << "triangle " << t;  // the knob's top, including the pole
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(TeapotTest, WeldedMeshIsConsistentlyOrientedAcrossPatchSeams) {
  // Every edge is used at most twice, and twice only in opposite directions: the winding is
  // consistent across patch seams, and welding left no cracks (coincident edges are shared).
  const Mesh mesh = make_teapot(8);
  std::map<std::pair<Vec3, Vec3>, int, bool (*)(const std::pair<Vec3, Vec3>&, const std::pair<Vec3, Vec3>&)>
      directed([](const std::pair<Vec3, Vec3>& a, const std::pair<Vec3, Vec3>& b) {
        const auto key = [](const std::pair<Vec3, Vec3>& e) {
          return std::make_tuple(e.first.x, e.first.y, e.first.z, e.second.x, e.second.y, e.second.z);
        };
        return key(a) < key(b);
      });
  // Keyed by position (not vertex index): vertices at a seam differ by uv but share positions.
  for (const IVec3& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) directed[{mesh.positions[tri[k]], mesh.positions[tri[(k + 1) % 3]]}]++;
  }
  std::size_t shared = 0, boundary = 0;
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "an edge is used twice in the same direction: inconsistent winding";
    if (directed.count({edge.second, edge.first}))
      ++shared;
    else
      ++boundary;
  }
  EXPECT_GT(shared, 20u * boundary);  // boundaries only at the rim/lid gap, spout tip, handle and spout ends
}

// Orthographic occupancy mask of the teapot, rays along -axis_w; returns rows of 0/1.
std::vector<std::vector<int>> occupancy(const EmbreeScene& scene, Vec3 right, Vec3 up, Vec3 toward_viewer,
                                        int n) {
  std::vector<std::vector<int>> mask(n, std::vector<int>(n, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = -4.0f + 8.0f * (i + 0.5f) / n, y = -2.5f + 8.0f * (j + 0.5f) / n;
      Ray ray{x * right + y * up + 10.0f * toward_viewer, -toward_viewer};
      mask[j][i] = bool(scene.intersect(ray));
    }
  return mask;
}

// Connected components (4-neighbour) of cells equal to `value`; returns (count, cells per component
// that does not touch the border, their mean column).
struct Components {
  int count = 0;
  std::vector<double> inner_mean_column;
};
Components components(const std::vector<std::vector<int>>& mask, int value) {
  const int n = int(mask.size());
  std::vector<std::vector<int>> seen(n, std::vector<int>(n, 0));
  Components out;
  for (int j0 = 0; j0 < n; ++j0)
    for (int i0 = 0; i0 < n; ++i0) {
      if (mask[j0][i0] != value || seen[j0][i0]) continue;
      ++out.count;
      bool border = false;
      double sum = 0;
      int cells = 0;
      std::queue<std::pair<int, int>> q;
      q.push({j0, i0});
      seen[j0][i0] = 1;
      while (!q.empty()) {
        auto [j, i] = q.front();
        q.pop();
        border |= i == 0 || j == 0 || i == n - 1 || j == n - 1;
        sum += i, ++cells;
        for (auto [dj, di] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int a = j + dj, b = i + di;
          if (a >= 0 && b >= 0 && a < n && b < n && mask[a][b] == value && !seen[a][b])
            seen[a][b] = 1, q.push({a, b});
        }
      }
      if (!border) out.inner_mean_column.push_back(sum / cells);
    }
  return out;
}

EmbreeScene teapot_scene(int level) {
  EmbreeScene scene;
  scene.add_mesh(make_teapot(level));
  scene.commit();
  return scene;
}

TEST(TeapotTest, SideSilhouetteIsOneShapeWhoseOnlyHoleIsInsideTheHandle) {
  const EmbreeScene scene = teapot_scene(12);
  const int n = 240;
  // Seen from the side (native -y, world +z toward the viewer): spout right, handle left.
  const auto side = occupancy(scene, Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), n);
  EXPECT_EQ(components(side, 1).count, 1);
  const Components holes = components(side, 0);
  ASSERT_EQ(holes.inner_mean_column.size(), 1u) << "expected exactly the handle's hole";
  const double hole_x = -4.0 + 8.0 * (holes.inner_mean_column[0] + 0.5) / n;
  EXPECT_GT(hole_x, -2.9);  // between the handle's outer edge (x = -3) ...
  EXPECT_LT(hole_x, -2.0);  // ... and the body (|x| <= 2)
  // From the front (native +x toward the viewer) handle and spout hide behind the body: no hole.
  const auto front = occupancy(scene, Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3(1, 0, 0), n);
  EXPECT_EQ(components(front, 1).count, 1);
  EXPECT_TRUE(components(front, 0).inner_mean_column.empty());
}

TEST(TeapotTest, RaysAimedAtTheBodyFromAllDirectionsHitAndMostlyFromTheFront) {
  // Seen from outside, an outward-oriented surface shows its front (dot(d, n) < 0) except through
  // openings into the inside: the rim/lid gap, the spout's mouth. We allow 1% for those (measured:
  // 0.13% of 200,000 such rays see the inside).
  const EmbreeScene scene = teapot_scene(12);
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  std::uniform_real_distribution<float> box(-0.5f, 0.5f);
  int front = 0;
  const int count = 4000;
  for (int k = 0; k < count; ++k) {
    const Vec3 d = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    const Vec3 centre(0.0f, 1.2f, 0.0f);
    const Vec3 target = centre + Vec3(box(rng), box(rng), box(rng));  // well inside the body
    const auto hit = scene.intersect(Ray{target - 10.0f * d, d});
    ASSERT_TRUE(hit) << "ray " << k << " aimed at the body missed";
    front += glm::dot(hit->geometric_normal, d) < 0.0f;
  }
  EXPECT_GT(front, 0.99 * count) << front << " of " << count;
}

}  // namespace
}  // namespace envmap
