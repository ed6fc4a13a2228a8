#pragma once
/// Environment importance sampling: a piecewise-constant 2D distribution over the directions
/// of a map, for next-event estimation in the ray tracer (render/rough_sampling.h).
///
/// The domain is a latitude-longitude grid in MAP space (mapping.h's u, v): a lat-long map's
/// own texels; any other layout a W x H = 2H x H grid with H = clamp(round(pi / texel_angle),
/// 16, 1024) read bilinearly at the cell centres. Cell (i, j) gets probability
///   P_ij = w_ij / sum w,   w_ij = Y_ij * Omega_j,
/// Omega_j = (cos theta_j - cos theta_j+1) 2 pi / W the cell's solid angle (the sin theta
/// weighting of a lat-long texel, exactly integrated) and Y_ij the largest luminance
/// (Rec. 709 weights) of the cell and its 8 neighbours (u wraps, v clamps): the map's radiance
/// as bilinear filtering spreads it, so that no direction a bilinear read finds light in has
/// density 0. Within the cell the direction is uniform in solid angle (uniform in phi and
/// cos theta), so the density is pdf(d) = P_ij / Omega_j. A black map falls back to the
/// uniform sphere. Sampling is a row from the marginal CDF, a column from the row's CDF, by
/// binary search, the two numbers' remainders placing the point in the cell.
/// The map's rotation (to_world) is applied: sample() returns and pdf() takes world directions.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "envmap/core/guided_search.h"
#include "envmap/core/types.h"
#include "envmap/environment/environment_map.h"

namespace envmap {

class EnvironmentSampler {
 public:
  /// Builds the distribution of `map` (reads every grid cell once).
  explicit EnvironmentSampler(const EnvironmentMap& map);

  struct Sample {
    Vec3 direction{0.0f, 0.0f, 1.0f};  ///< unit, world space
    float pdf = 0.0f;                  ///< per unit solid angle, > 0
  };
  /// A direction from two uniform numbers in [0, 1).
  Sample sample(float u1, float u2) const;
  /// out[k] = sample(u1[k], u2[k]) for k < count, bit for bit. Each sample's row CDF search
  /// finds its column CDF in a different place of a table of megabytes, two cache misses in a
  /// row (15 % of a rough mirror's render was spent in them); here the lines are requested
  /// for all of them first, so that the misses overlap.
  void sample_many(const float* u1, const float* u2, std::size_t count, Sample* out) const;
  /// The density of sample() at world direction `direction` (unit), per unit solid angle.
  float pdf(const Vec3& direction) const;

  int width() const { return m_width; }
  int height() const { return m_height; }
  /// Whether the map is black (the sampler is then uniform; the map lights nothing).
  bool black() const { return m_black; }
  /// P_ij above (for tests).
  float cell_probability(int i, int j) const;

 private:
  int m_width = 0, m_height = 0;
  bool m_black = false;
  Mat3 m_to_world{1.0f}, m_map_from_world{1.0f};
  std::vector<float> m_row_cdf;     // height + 1 entries, 0 .. 1
  std::vector<float> m_column_cdf;  // height rows of width + 1 entries, 0 .. 1
  std::vector<float> m_row_probability;
  std::vector<float> m_cos_edge;    // cos theta at row edges, height + 1 entries
  // core/guided_search.h's guides: kGuideBuckets + 1 entries for m_row_cdf, then as many per row
  std::vector<std::uint32_t> m_row_guide, m_column_guide;
  // Row j's column CDF (m_width + 1 entries) and its guide (kGuideBuckets + 1 entries).
  float* column_cdf(int j) { return &m_column_cdf[std::size_t(j) * (std::size_t(m_width) + 1)]; }
  const float* column_cdf(int j) const { return &m_column_cdf[std::size_t(j) * (std::size_t(m_width) + 1)]; }
  std::uint32_t* column_guide(int j) {
    return &m_column_guide[std::size_t(j) * (std::size_t(kGuideBuckets) + 1)];
  }
  const std::uint32_t* column_guide(int j) const {
    return &m_column_guide[std::size_t(j) * (std::size_t(kGuideBuckets) + 1)];
  }
};

/// The sampler of `map`, built on first request and shared while the map lives (a small
/// thread-safe cache keyed by the map object).
std::shared_ptr<const EnvironmentSampler> environment_sampler(const std::shared_ptr<const EnvironmentMap>& map);

}  // namespace envmap
