#include "envmap/render/deferred_radiance.h"

namespace envmap {

DeferredRadiance::DeferredRadiance(const EnvironmentMap& map, Filter filter, ShadedSample* samples,
                                   RenderProfile* profile)
    : m_map(map), m_filter(filter), m_samples(samples), m_profile(profile) {}

void DeferredRadiance::flush() {
  const ProfileClock::time_point start = m_profile ? ProfileClock::now() : ProfileClock::time_point{};
  if (m_lookups > 0)
    m_map.sample_batch(DirectionArrays{m_x, m_y, m_z}, m_lookups, m_filter, LevelBy::Cone, m_cone, m_texel);
  const std::size_t channels = std::size_t(m_map.channels());
  std::size_t lookup = 0;
  for (std::size_t k = 0; k < m_terms; ++k) {
    const Term& t = m_term[k];
    if (!t.lookup) {
      m_samples[t.slot].color += t.value;
      continue;
    }
    const float* v = m_texel + lookup++ * channels;
    const Color radiance = channels >= 3 ? Color(v[0], v[1], v[2]) : Color(v[0]);  // EnvironmentMap::sample's
    const Color l = t.value * radiance;
    m_samples[t.slot].color += t.weighted ? l * t.mis : l;
  }
  if (m_profile) {
    m_profile->lookup_ns += nanoseconds(start, ProfileClock::now());
    m_profile->lookups += double(m_lookups);
  }
  m_terms = m_lookups = 0;
}

}  // namespace envmap
