// The ray tracer at a sampled surface: rough, or the Lambert lobe of Diffuse / Phong
// (RaytraceRenderer::rough_hit; the maths in rough_sampling.h).
#include <cstdint>

#include "envmap/render/raytrace_renderer.h"

#include "envmap/render/rough_sampling.h"

namespace envmap {

RaytraceRenderer::RoughChild RaytraceRenderer::rough_hit(const RoughBsdf& bsdf, const Vec3& wo, const Vec3& position,
                                                         const Vec3& facing_ng, float offset, float transmission_scale,
                                                         int depth, const SampleKey& key,
                                                         const EnvironmentSampler::Sample* light) const {
  // The origin moved off the surface to the side a direction leaves into.
  auto origin = [&](const Vec3& w) { return position + (glm::dot(w, facing_ng) >= 0.0f ? offset : -offset) * facing_ng; };
  // The child is the last ray (depth + 1 = max_depth): it reads the map unoccluded, so the
  // next-event estimate must not test occlusion either (the same estimator, cut at max_depth).
  const bool cut = depth + 1 >= m_max_depth;
  auto visible = [&](const Vec3& w) {
    if (cut) return true;
    Ray shadow;
    shadow.origin = origin(w);
    shadow.direction = w;
    return !m_accel->occluded(shadow);
  };
  const RoughStep step =
      rough_step(bsdf, wo, m_env_sampler.get(), key, std::uint32_t(depth), visible, LightStrategy::Mis,
                 light);
  RoughChild out;
  out.lit = step.lit;
  out.light_direction = step.light_direction;
  // Light arriving through the surface (from the far side) is scaled as a transmitted ray's
  // radiance (raytrace_renderer.cpp's radiance_scale; the BSDF is in its symmetric form).
  out.light_weight = glm::dot(step.light_direction, facing_ng) < 0.0f ? step.light_weight * transmission_scale
                                                                      : step.light_weight;
  out.continues = step.continues;
  if (!step.continues) return out;
  out.ray.origin = origin(step.next.direction);
  out.ray.direction = step.next.direction;
  out.weight = step.next.weight;
  out.pdf = step.next.pdf;
  out.transmitted = step.next.transmitted;
  return out;
}

}  // namespace envmap
