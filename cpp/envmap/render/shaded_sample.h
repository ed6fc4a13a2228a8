#pragma once
/// Internal: what a renderer returns for one primary ray — its radiance and the AOV values
/// documented in options.h.

#include <cstdint>
#include <limits>

#include "envmap/core/types.h"

namespace envmap {

struct ShadedSample {
  Color color{0.0f};
  float depth = std::numeric_limits<float>::infinity();
  Vec3 normal{0.0f};
  Vec3 position{0.0f};
  float object_id = -1.0f;
  Vec3 direction{0.0f};
  Vec2 uv{0.0f};
  std::uint8_t label = 0;   ///< raytrace mode: path_label.h's Label code
  std::uint32_t flags = 0;  ///< raytrace mode: path_label.h's flag bits
};

}  // namespace envmap
