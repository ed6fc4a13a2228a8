// Environment-map files: every layout round-trips bit-exactly through EXR, the crosses unfold
// so that neighbouring pixels hold neighbouring directions, mirror flips faces, and bad shapes
// are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/map_io.h"
#include "envmap/environment/mapping.h"
#include "envmap/image/image_io.h"

namespace envmap {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("envmap_map_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// Each texel holds its own centre direction (x, y, z) -- a map that says where it points.
std::shared_ptr<CubeMap> direction_cube(int n) {
  FloatBuffer data;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 d = cube_dir(f, Vec2((i + 0.5f) / n, (j + 0.5f) / n));
        data.insert(data.end(), {d.x, d.y, d.z});
      }
  return std::make_shared<CubeMap>(n, 3, std::move(data));
}

std::shared_ptr<CubeMap> random_cube(int n, int c) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 5.0f);
  FloatBuffer data(6 * std::size_t(n) * n * c);
  for (float& v : data) v = u(rng);
  return std::make_shared<CubeMap>(n, c, std::move(data));
}

bool same_floats(const float* a, const float* b, std::size_t n) { return std::equal(a, a + n, b); }

class EnvMapIoCube : public ::testing::TestWithParam<const char*> {};

TEST_P(EnvMapIoCube, RoundTripIsBitExactInExr) {
  const std::string layout = GetParam();
  const auto cube = random_cube(7, 3);
  const std::string path = (temp_dir() / (layout + (layout == "faces" ? "_{face}.exr" : ".exr"))).string();
  save_environment(*cube, path, layout);
  const auto loaded = load_environment(path);  // auto-detected
  ASSERT_EQ(loaded->layout(), Layout::Cube);
  const auto& back = static_cast<const CubeMap&>(*loaded);
  ASSERT_EQ(back.size(), 7);
  EXPECT_TRUE(same_floats(back.data(), cube->data(), 6 * 49 * 3));
  const auto explicit_layout = load_environment(path, layout);
  EXPECT_TRUE(same_floats(static_cast<const CubeMap&>(*explicit_layout).data(), cube->data(), 6 * 49 * 3));
}

INSTANTIATE_TEST_SUITE_P(Layouts, EnvMapIoCube, ::testing::Values("cross", "vcross", "strip", "faces"));

TEST(EnvMapIo, LatLongAndSphereRoundTripsAreBitExact) {
  const auto cube = random_cube(8, 3);
  const auto latlong = to_latlong(*cube, 32);
  const auto sphere = to_sphere(*cube, 20);
  const std::string lpath = (temp_dir() / "ll.exr").string(), spath = (temp_dir() / "sphere.exr").string();
  save_environment(*latlong, lpath);
  save_environment(*sphere, spath);
  const auto l = load_environment(lpath);
  ASSERT_EQ(l->layout(), Layout::LatLong);
  EXPECT_TRUE(same_floats(static_cast<const LatLongMap&>(*l).image().data(), latlong->image().data(),
                          latlong->image().size()));
  const auto s = load_environment(spath, "sphere");
  ASSERT_EQ(s->layout(), Layout::Sphere);
  EXPECT_TRUE(same_floats(static_cast<const SphereMap&>(*s).image().data(), sphere->image().data(),
                          sphere->image().size()));
  // A square image is not detected: sphere maps are read only when asked for.
  EXPECT_THROW(load_environment(spath), InvalidArgument);
}

// In a cross, two side-by-side pixels that both hold faces must hold directions less than
// ~1.5 texels apart: the faces are unfolded so that edges meet. This checks the placement
// against geometry, not against the layout table it implements.
void expect_edges_meet(const Image& img, int n, const std::string& layout) {
  const float limit = 1.6f * (2.0f / n);  // a diagonal texel step at a face centre is 1.41 * 2/N
  int pairs = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const Vec3 a = img.rgb(x, y);
      if (glm::length(a) < 0.5f) continue;  // empty cell
      for (const IVec2 step : {IVec2(1, 0), IVec2(0, 1)}) {
        const int x2 = x + step.x, y2 = y + step.y;
        if (x2 >= img.width() || y2 >= img.height()) continue;
        const Vec3 b = img.rgb(x2, y2);
        if (glm::length(b) < 0.5f) continue;
        const bool across_cells = (x / n != x2 / n) || (y / n != y2 / n);
        if (across_cells) ++pairs;
        ASSERT_LT(std::acos(std::min(1.0f, glm::dot(a, b))), limit)
            << layout << ": pixels (" << x << "," << y << ") and (" << x2 << "," << y2
            << ") are not neighbours";
      }
    }
  EXPECT_EQ(pairs, 5 * n) << layout << ": five face edges are joined in a cross";
}

TEST(EnvMapIo, CrossesUnfoldWithEdgesMeeting) {
  const int n = 6;
  const auto cube = direction_cube(n);
  const Image cross = cube_to_image(*cube, FileLayout::Cross);
  ASSERT_EQ(cross.width(), 4 * n);
  ASSERT_EQ(cross.height(), 3 * n);
  expect_edges_meet(cross, n, "cross");
  const Image vcross = cube_to_image(*cube, FileLayout::VCross);
  ASSERT_EQ(vcross.width(), 3 * n);
  ASSERT_EQ(vcross.height(), 4 * n);
  expect_edges_meet(vcross, n, "vcross");
  // docs/conventions.md: +Y above +Z; the middle row -X, +Z, +X, -Z; -Y below +Z. Cell centres point along the axes.
  auto centre = [&](const Image& img, int col, int row) { return img.rgb(col * n + n / 2, row * n + n / 2); };
  const struct {
    int col, row;
    Vec3 axis;
  } cross_cells[] = {{1, 0, {0, 1, 0}}, {0, 1, {-1, 0, 0}}, {1, 1, {0, 0, 1}},
                     {2, 1, {1, 0, 0}}, {3, 1, {0, 0, -1}}, {1, 2, {0, -1, 0}}};
  for (const auto& c : cross_cells)
    EXPECT_GT(glm::dot(centre(cross, c.col, c.row), c.axis), 0.95f) << c.col << "," << c.row;
  EXPECT_GT(glm::dot(centre(vcross, 1, 3), Vec3(0, 0, -1)), 0.95f);
  // -Z in the vertical cross is rotated 180 degrees: its top row is the face's bottom row (y = -1).
  EXPECT_LT(vcross.rgb(n + n / 2, 3 * n).y, -0.5f);
  // The strip holds the faces in order left to right.
  const Image strip = cube_to_image(*cube, FileLayout::Strip);
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) EXPECT_GT(glm::dot(centre(strip, f, 0), axes[f]), 0.95f) << kCubeFaceNames[f];
}

TEST(EnvMapIo, MirrorFlipsEachFaceLeftRight) {
  const int n = 5;
  const auto cube = random_cube(n, 3);
  const std::string path = (temp_dir() / "mirror_cross.exr").string();
  save_environment(*cube, path, "cross");
  const auto loaded = load_environment(path, "auto", true);
  const auto& mirrored = static_cast<const CubeMap&>(*loaded);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(mirrored.data()[((f * n + j) * n + i) * 3 + c],
                    cube->data()[((f * n + j) * n + (n - 1 - i)) * 3 + c]);
  // Saving mirrored and loading mirrored is the identity, in every cube layout.
  for (const char* layout : {"cross", "vcross", "strip"}) {
    const std::string p = (temp_dir() / (std::string("mirror_") + layout + ".exr")).string();
    save_environment(*cube, p, layout, true);
    const auto back = load_environment(p, layout, true);
    EXPECT_TRUE(same_floats(static_cast<const CubeMap&>(*back).data(), cube->data(), 6 * n * n * 3))
        << layout;
  }
  const std::string faces = (temp_dir() / "mirror_{face}.exr").string();
  save_environment(*cube, faces, "faces", true);
  EXPECT_TRUE(same_floats(static_cast<const CubeMap&>(*load_environment(faces, "faces", true)).data(),
                          cube->data(), 6 * n * n * 3));
}

void expect_invalid(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    for (const std::string& s : needles)
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what() << " lacks " << s;
  }
}

TEST(EnvMapIo, DetectionNamesTheFileTheSizeAndTheAcceptedShapes) {
  EXPECT_EQ(detect_layout(2048, 1024), FileLayout::LatLong);
  EXPECT_EQ(detect_layout(400, 300), FileLayout::Cross);
  EXPECT_EQ(detect_layout(300, 400), FileLayout::VCross);
  EXPECT_EQ(detect_layout(600, 100), FileLayout::Strip);
  expect_invalid([] { detect_layout(401, 300); }, {"401x300"});
  const std::string path = (temp_dir() / "odd.exr").string();
  write_image(path, Image(30, 20, 3));
  expect_invalid([&] { load_environment(path); },
                 {path, "30x20", "2:1", "4:3", "3:4", "6:1", "{face}", "sphere"});
  expect_invalid([&] { load_environment(path, "cross"); }, {path, "4N x 3N", "30x20"});
  expect_invalid([&] { load_environment(path, "cube"); },
                 {"unknown environment-map layout \"cube\"", "vcross"});
  expect_invalid([&] { load_environment(path, "faces"); }, {"{face}"});
  EXPECT_THROW(load_environment((temp_dir() / "missing.exr").string()), FileNotFound);
}

TEST(EnvMapIo, UnequalFaceFilesAreRejected) {
  const auto cube = random_cube(4, 3);
  const std::string pattern = (temp_dir() / "uneq_{face}.exr").string();
  save_environment(*cube, pattern);
  write_image((temp_dir() / "uneq_posz.exr").string(), Image(5, 5, 3));
  expect_invalid([&] { load_environment(pattern); }, {"uneq_posz.exr", "5x5", "4x4"});
}

TEST(EnvMapIo, SavingNeedsTheMatchingKindOfMap) {
  const auto cube = random_cube(4, 3);
  const auto latlong = to_latlong(*cube, 16);
  expect_invalid([&] { save_environment(*latlong, (temp_dir() / "x.exr").string(), "cross"); },
                 {"latlong", "cross", "cube"});
  expect_invalid([&] { save_environment(*cube, (temp_dir() / "x.exr").string(), "faces"); }, {"{face}"});
}

}  // namespace
}  // namespace envmap
