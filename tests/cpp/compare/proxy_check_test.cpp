// proxy_check.h's per-ray test against hand-computed intersections: a unit box and a unit
// sphere proxy around the origin, rays from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <utility>

#include "envmap/compare/proxy_check.h"
#include "envmap/environment/lat_long_map.h"

namespace envmap {
namespace {

std::shared_ptr<const EnvironmentMap> grey_map() {
  Image image(8, 4, 3);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 8; ++i) image.set_rgb(i, j, Color(0.5f));
  }
  return std::make_shared<LatLongMap>(std::move(image));
}

TEST(ProxyCheck, BoxProxyAgainstHandComputedHits) {
  const Probe probe(grey_map(), Vec3(0.0f), BoxProxy{Vec3(-1.0f), Vec3(1.0f)});
  const float tol = kProxyTolerance * std::sqrt(12.0f);  // the diagonal is 2 sqrt(3)
  EXPECT_FLOAT_EQ(proxy_size(probe), std::sqrt(12.0f));
  const Vec3 o(0.0f), d = glm::normalize(Vec3(1.0f, 0.5f, 0.0f));  // exits at (1, 0.5, 0)
  EXPECT_FALSE(proxy_disagrees(probe, o, d, Vec3(1.0f, 0.5f, 0.0f)));
  EXPECT_FALSE(proxy_disagrees(probe, o, d, Vec3(1.0f, 0.5f, 0.0f) + 0.9f * tol * d));
  EXPECT_TRUE(proxy_disagrees(probe, o, d, Vec3(1.0f, 0.5f, 0.0f) + 1.1f * tol * d));
  EXPECT_TRUE(proxy_disagrees(probe, o, d, std::nullopt));  // escapes where the box says a wall
  // From outside the proxy the lookup takes the map as infinitely far: agree only on escape.
  EXPECT_FALSE(proxy_disagrees(probe, Vec3(2.0f, 0.0f, 0.0f), d, std::nullopt));
  EXPECT_TRUE(proxy_disagrees(probe, Vec3(2.0f, 0.0f, 0.0f), d, Vec3(5.0f, 1.5f, 0.0f)));
}

TEST(ProxyCheck, SphereProxyAgainstHandComputedHits) {
  const Probe probe(grey_map(), Vec3(0.0f), SphereProxy{Vec3(0.0f), 2.0f});
  EXPECT_FLOAT_EQ(proxy_size(probe), 4.0f);
  const Vec3 o(0.0f, 1.0f, 0.0f), d(1.0f, 0.0f, 0.0f);  // exits at (sqrt 3, 1, 0)
  const Vec3 exit(std::sqrt(3.0f), 1.0f, 0.0f);
  EXPECT_FALSE(proxy_disagrees(probe, o, d, exit));
  EXPECT_TRUE(proxy_disagrees(probe, o, d, exit + 1.1f * kProxyTolerance * 4.0f * d));
  EXPECT_TRUE(proxy_disagrees(probe, o, d, std::nullopt));
}

TEST(ProxyCheck, NoParallaxNeverDisagrees) {
  const Probe probe(grey_map(), Vec3(0.0f));
  EXPECT_EQ(proxy_size(probe), 0.0f);
  EXPECT_FALSE(proxy_disagrees(probe, Vec3(0.0f), Vec3(1.0f, 0.0f, 0.0f), Vec3(3.0f, 0.0f, 0.0f)));
  EXPECT_FALSE(proxy_disagrees(probe, Vec3(0.0f), Vec3(1.0f, 0.0f, 0.0f), std::nullopt));
}

}  // namespace
}  // namespace envmap
