#pragma once
/// The ray tracer's map reads, deferred and done in batches. A path's radiance is a sum of
/// terms, each either known at once (an emission, a lit surface's colour) or the map along a
/// direction times a factor (and an MIS weight): a ray that left the scene, or a next-event
/// estimate's light sample. Read one at a time, those lookups
/// wait on a cache miss each (perf: a quarter of a glass render); collected over a tile's paths
/// they go through EnvironmentMap::sample_batch (vectorised lat-long coordinates, texels
/// prefetched ahead), bit for bit the single lookups' values. flush() then adds every term to
/// its slot in the order the terms were made, so each slot's sum rounds exactly as adding them
/// one by one would. Fixed capacity, no heap: add_*() flush when full (a slot's terms still
/// arrive in order).

#include <cstddef>
#include <cstdint>

#include "envmap/core/types.h"
#include "envmap/environment/environment_map.h"
#include "envmap/render/render_profile.h"
#include "envmap/render/shaded_sample.h"

namespace envmap {

class DeferredRadiance {
 public:
  /// Terms (and lookups) held before a flush.
  static constexpr std::size_t kCapacity = 1024;

  /// Reads `map` with `filter` (the cone angle picks the level, as EnvironmentMap::sample).
  /// `samples[slot].color` receives the terms; they must stay valid while terms are pending.
  /// With `profile`, each flush's time and reads are added to its lookup_ns and lookups.
  DeferredRadiance(const EnvironmentMap& map, Filter filter, ShadedSample* samples,
                   RenderProfile* profile = nullptr);
  DeferredRadiance(const DeferredRadiance&) = delete;
  DeferredRadiance& operator=(const DeferredRadiance&) = delete;

  /// samples[slot].color += value, in turn.
  void add(std::uint32_t slot, const Color& value) {
    if (m_terms == kCapacity) flush();
    m_term[m_terms++] = Term{value, slot, 1.0f, false, false};
  }
  /// samples[slot].color += factor * map(direction, cone) (then * mis if weighted), in turn: the same
  /// arithmetic as `factor * map.sample(direction, filter, cone)` [* mis]. Inline: a call per
  /// escaping ray cost a tenth of a render whose rays mostly miss.
  void add_lookup(std::uint32_t slot, const Color& factor, const Vec3& direction, float cone, bool weighted,
                  float mis) {
    if (m_terms == kCapacity) flush();
    // Field by field: a Term built on the stack and copied whole stalls on store forwarding (perf).
    Term& t = m_term[m_terms++];
    t.value = factor;
    t.slot = slot;
    t.mis = mis;
    t.lookup = true;
    t.weighted = weighted;
    m_x[m_lookups] = direction.x, m_y[m_lookups] = direction.y, m_z[m_lookups] = direction.z;
    m_cone[m_lookups++] = cone;
  }
  /// Does the pending lookups and adds every pending term to its slot.
  void flush();

 private:
  struct Term {
    Color value;           // the term, or the factor of a lookup
    std::uint32_t slot;
    float mis;
    bool lookup, weighted;
  };
  const EnvironmentMap& m_map;
  Filter m_filter;
  ShadedSample* m_samples;
  RenderProfile* m_profile;
  std::size_t m_terms = 0, m_lookups = 0;
  Term m_term[kCapacity];
  float m_x[kCapacity], m_y[kCapacity], m_z[kCapacity], m_cone[kCapacity];
  float m_texel[kCapacity * kMaxMapChannels];
};

}  // namespace envmap
