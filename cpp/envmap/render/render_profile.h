#pragma once
/// Where a render's time went (RenderResult::profile), and the clock that measures it.

#include <chrono>

namespace envmap {

/// Summed over all threads (so with T threads, about T times the wall time), per stage of the
/// tile loop (render.cpp): camera rays generated, primary rays intersected (16-wide packets),
/// and shaded (the mode's renderer: surface point, shading core, map lookups; in raytrace mode
/// also every secondary ray). Within shading, two parts are timed on their own: the ray
/// tracer's secondary rays intersected (its wavefront's rounds; shadow rays stay in the steps
/// that cast them) and the batched map reads (DeferredRadiance's flushes, both modes). Measured
/// with std::chrono::steady_clock (a few readings per 256 rays or 1024 reads, well under 1%);
/// never changes the image. Divide a time by its count for ns per ray or per read.
struct RenderProfile {
  double generate_ns = 0.0;
  double intersect_ns = 0.0;
  double shade_ns = 0.0;
  double rays = 0.0;  ///< primary rays (pixels x passes)
  double secondary_intersect_ns = 0.0;  ///< of shade_ns
  double secondary_rays = 0.0;          ///< closest-hit rays after the primary ones (raytrace)
  double lookup_ns = 0.0;               ///< of shade_ns
  double lookups = 0.0;                 ///< map reads through the batch

  RenderProfile& operator+=(const RenderProfile& other) {
    generate_ns += other.generate_ns;
    intersect_ns += other.intersect_ns;
    shade_ns += other.shade_ns;
    rays += other.rays;
    secondary_intersect_ns += other.secondary_intersect_ns;
    secondary_rays += other.secondary_rays;
    lookup_ns += other.lookup_ns;
    lookups += other.lookups;
    return *this;
  }
};

using ProfileClock = std::chrono::steady_clock;

/// The nanoseconds from `from` to `to`.
inline double nanoseconds(ProfileClock::time_point from, ProfileClock::time_point to) {
  return double(std::chrono::duration_cast<std::chrono::nanoseconds>(to - from).count());
}

}  // namespace envmap
