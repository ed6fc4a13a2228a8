#pragma once
/// Environment maps: radiance arriving from a direction, stored as a lat-long image, a cube
/// map or a sphere map. The conventions (which direction lands on which texel) are in
/// mapping.h; filtering (bilinear, seamless cube edges, mip pyramids) in sampling.h.

#include <array>
#include <memory>
#include <string>

#include "envmap/core/types.h"
#include "envmap/image/image.h"

namespace envmap {

enum class Filter { Nearest, Bilinear, Trilinear };
enum class Layout { LatLong, Cube, Sphere };

/// Parses "nearest" | "bilinear" | "trilinear"; throws InvalidArgument listing them otherwise.
Filter parse_filter(const std::string& name);
const char* filter_name(Filter filter);

class EnvironmentMap {
 public:
  virtual ~EnvironmentMap() = default;
  virtual Layout layout() const = 0;

  /// Radiance from world direction `dir` (need not be unit; must be non-zero and finite).
  /// For Trilinear, the mip level is chosen from `cone_angle`: the full apex angle in radians
  /// of the cone of directions the lookup stands for (0 = the finest level). Nearest and
  /// Bilinear ignore it and read level 0.
  virtual Color sample(const Vec3& dir, Filter filter, float cone_angle = 0.0f) const = 0;
  /// As sample(), with an explicit mip level (fractional levels blend two levels; clamped).
  virtual Color sample_lod(const Vec3& dir, Filter filter, float lod) const = 0;
  /// Number of mip levels (1 + floor(log2(max size))).
  virtual int mip_levels() const = 0;
};

}  // namespace envmap
