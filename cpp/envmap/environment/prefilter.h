#pragma once
/// GGX-prefiltered environment maps (Karis 2013, "Real Shading in Unreal Engine 4"; Filament's
/// cmgen): level k of a PrefilteredMap holds the environment convolved with the GGX lobe of
/// roughness alpha_k under the N = V = R assumption,
///
///   L_k(R) = integral L(l) D(h) max(0, R.l) dl / integral D(h) max(0, R.l) dl,  h = (R + l)/|R + l|
///
/// (D of material/microfacet.h; with N = V = R the density of l = reflect(-R, h) for h drawn from
/// D(h) (n.h) is D(h) / 4, and each sample is weighted by n.l). Estimated per texel with the
/// same N Hammersley half vectors for every texel (u1 = (i + 1/2)/N, u2 = radical inverse of i),
/// so the result is a pure function of the texel: bit-identical for any thread count.
///
/// ALPHA PER LEVEL (the one mapping; Filament's): perceptual roughness is linear in the level,
///   alpha_for_level(k) = (k / (levels - 1))^2,   level_for_alpha(alpha) = sqrt(alpha) (levels - 1),
/// so level 0 is the mirror (alpha = 0; the source itself) and the last level alpha = 1.
///
/// FILTERED IMPORTANCE SAMPLING (Krivanek & Colbert 2007): a sample of density p (per solid
/// angle) stands for Omega_s = 1 / (N p) steradians; it reads the source's mip pyramid
/// (trilinearly, seamless across cube edges) at lod = 1/2 log2(Omega_s / Omega_p) + 1, Omega_p
/// the solid angle of a level-0 source texel (cube 4 pi / (6 N^2), lat-long 4 pi / (W H)); the
/// +1 is the paper's bias (a texel footprint is a box, the sample's a smooth lobe). So a sun of
/// 1e5 is spread over the footprint of each sample instead of being hit or missed.
/// Cube sources are read through padded_cube.h (the same values as the seam-aware read, without
/// tests on face edges), several samples at a time.
///
/// LEVEL SIZES: level 0 has `size` texels per cube face edge (lat-long: `size` rows, width
/// scaled to keep the source's aspect), default the source's; level k has max(1, size >> k)
/// (lat-long: both dimensions halved, at least 1). Level 0 at the source size is a copy of its
/// texels; at another size it is the source read trilinearly at the lod of the output texel.
/// The levels are in the source's map space and carry its to_world and scale, so lookups are
/// in world space like any map's.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "envmap/core/progress.h"
#include "envmap/core/types.h"
#include "envmap/environment/environment_map.h"

namespace envmap {

/// Options of prefilter_ggx(); checked there (InvalidArgument naming the field).
struct PrefilterOptions {
  int levels = 6;                 ///< 1..16
  int samples = 1024;             ///< half vectors per texel, 1..65536
  std::optional<int> size;        ///< level-0 face edge / rows, 1..8192; none = the source's
  int threads = 0;                ///< as parallel_for (0 = all)
  /// Filtered importance sampling (the header); false reads level 0 of the source for every
  /// sample: the plain Karis estimator, for comparison (fireflies from a sun).
  bool filtered = true;
  Progress* progress = nullptr;   ///< advanced per output row; cancellation checked per row
};

/// The header's alpha-per-level mapping. levels >= 1 (a single level is the mirror, alpha 0).
double alpha_for_level(double level, int levels);
/// Its inverse, alpha clamped to [0, 1] (NaN reads 0).
double level_for_alpha(double alpha, int levels);

/// The levels of a prefiltered environment and their roughness.
class PrefilteredMap {
 public:
  /// `levels` are maps of one layout and channel count, level k for alpha_for_level(k).
  explicit PrefilteredMap(std::vector<std::shared_ptr<const EnvironmentMap>> levels);

  int levels() const { return int(m_levels.size()); }
  double alpha(int level) const { return alpha_for_level(level, levels()); }
  /// Level k (InvalidArgument outside [0, levels())).
  const std::shared_ptr<const EnvironmentMap>& level(int k) const;
  int channels() const { return m_levels.front()->channels(); }

  /// Radiance prefiltered for roughness alpha at world direction `dir`: the two levels around
  /// level_for_alpha(alpha) read bilinearly and blended linearly in the level (out: channels()).
  void lookup_into(const Vec3& dir, float alpha, float* out) const;
  Color lookup(const Vec3& dir, float alpha) const;

 private:
  std::vector<std::shared_ptr<const EnvironmentMap>> m_levels;
};

/// The prefiltered map of `source` (a CubeMap gives cube levels, a LatLongMap lat-long levels;
/// other layouts: InvalidArgument, convert them first). Throws InvalidArgument naming
/// "levels", "samples" or "size" when out of range, and naming the source when a texel is not
/// finite; Cancelled if options.progress is cancelled.
PrefilteredMap prefilter_ggx(const EnvironmentMap& source, const PrefilterOptions& options = {});

/// What the envmap mode's split sum reads (docs/glossy.md, "Split sum in envmap mode"):
/// kRenderPrefilterLevels levels of kRenderPrefilterSamples samples, level 0 of at most
/// kRenderPrefilterSize texels per cube face edge (cube maps of that size or less, and lat-long
/// maps of at most that many rows, are prefiltered as they are; any other map is first converted
/// to a cube of that size, world space). docs/glossy.md measures what that costs.
constexpr int kRenderPrefilterLevels = 6;
constexpr int kRenderPrefilterSamples = 256;
constexpr int kRenderPrefilterSize = 128;

/// The renderers' prefiltered `map`, built on first request and shared while the map lives (a
/// small thread-safe cache keyed by the map object, as sh_projection(): a changed map is another
/// object and is prefiltered anew).
std::shared_ptr<const PrefilteredMap> prefiltered_environment(const std::shared_ptr<const EnvironmentMap>& map);

}  // namespace envmap
