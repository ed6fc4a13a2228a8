#pragma once
/// A ray origin + t * direction, t in [t_min, t_max]. `direction` need not be unit length for
/// intersection, but every renderer passes unit directions so t is a distance.

#include <limits>

#include "envmap/core/types.h"

namespace envmap {

struct Ray {
  Vec3 origin{0.0f};
  Vec3 direction{0.0f, 0.0f, -1.0f};
  float t_min = 0.0f;
  float t_max = std::numeric_limits<float>::infinity();
};

}  // namespace envmap
