#pragma once
/// One step of a path at a rough surface in the ray tracer: direct light from the environment
/// by next-event estimation, combined with BSDF sampling by multiple importance sampling
/// (Veach 1997, the power heuristic), and the BSDF-sampled direction the path goes on along.
///
///   direct = f |cos| L(w_l) / p_l(w_l) * w_l,    w_l = p_l^2 / (p_l^2 + p_b^2) at w_l,
///   w_l drawn from the environment sampler (environment/importance.h), L(w_l) counted only if
///   a shadow ray finds it unoccluded (`visible`); the continuation w_b is drawn from the BSDF
///   (material/rough_bsdf.h) and, if it escapes to the map, counts L(w_b) times
///   w_b = p_b^2 / (p_b^2 + p_l^2) (escape_weight()). The two weights sum to 1 wherever both
///   densities are > 0 and the one technique with density > 0 gets weight 1, so the sum is
///   unbiased. The Bsdf and Environment strategies (tests) use one technique alone.
///
/// Random numbers (core/rng.h) at the step's bounce: sobol_pair() 0 for the BSDF's direction
/// and 1 for the environment sample (stratified over the pixel's samples), uniform_float()
/// dimension 3 for reflection vs transmission (dimension 0 is fresnel="sample"'s lobe choice).

#include <cstdint>

#include "envmap/core/rng.h"
#include "envmap/core/types.h"
#include "envmap/environment/importance.h"
#include "envmap/material/rough_bsdf.h"

namespace envmap {

enum class LightStrategy { Mis, Bsdf, Environment };

/// a^2 / (a^2 + b^2); 1 when a is infinite (a delta), 0 when a is 0.
inline float power_heuristic(float a, float b) {
  if (!(a < INFINITY)) return 1.0f;
  if (!(a > 0.0f)) return 0.0f;
  const float a2 = a * a, b2 = b * b;
  return a2 / (a2 + b2);
}

struct RoughStep {
  /// The next-event estimate, if it counts (the light sample is unoccluded and f > 0):
  /// light_weight times the map's radiance along light_direction, which the caller reads (the
  /// ray tracer batches those reads with the escaping rays').
  bool lit = false;
  Vec3 light_direction{0.0f};
  Color light_weight{0.0f};  ///< f |cos| w_l / p_l
  bool continues = false;    ///< the BSDF sample survived
  BsdfSample next;           ///< the continuation; its `pdf` feeds escape_weight()
};

/// The weight of the map's radiance along a BSDF-sampled direction `d` that escaped, drawn with
/// density `bsdf_pdf` (0: not BSDF-sampled at a rough vertex, weight 1).
inline float escape_weight(const EnvironmentSampler* env, float bsdf_pdf, const Vec3& d,
                           LightStrategy strategy = LightStrategy::Mis) {
  if (!(bsdf_pdf > 0.0f) || !env || strategy == LightStrategy::Bsdf) return 1.0f;
  if (strategy == LightStrategy::Environment) return 0.0f;
  return power_heuristic(bsdf_pdf, env->pdf(d));
}

/// The two random numbers of the environment sample rough_step() draws at `bounce`.
inline void light_numbers(const SampleKey& key, std::uint32_t bounce, float& v1, float& v2) {
  sobol_pair(key, bounce, 1, v1, v2);
}

/// The step at a rough surface seen from `wo` (unit, away from the surface). `visible(w)`:
/// whether the environment is unoccluded along w (a shadow ray). `env` may be null (no
/// next-event estimation: BSDF sampling alone). `drawn`: env's sample at light_numbers(),
/// if the caller has drawn it already (the ray tracer draws a round's samples together).
template <typename Visible>
RoughStep rough_step(const RoughBsdf& bsdf, const Vec3& wo, const EnvironmentSampler* env, const SampleKey& key,
                     std::uint32_t bounce, Visible&& visible, LightStrategy strategy = LightStrategy::Mis,
                     const EnvironmentSampler::Sample* drawn = nullptr) {
  RoughStep out;
  if (env && strategy != LightStrategy::Bsdf) {
    EnvironmentSampler::Sample light;
    if (drawn) {
      light = *drawn;
    } else {
      float v1 = 0.0f, v2 = 0.0f;
      light_numbers(key, bounce, v1, v2);
      light = env->sample(v1, v2);
    }
    const BsdfValue f = evaluate(bsdf, wo, light.direction);
    if ((f.value.r > 0.0f || f.value.g > 0.0f || f.value.b > 0.0f) && visible(light.direction)) {
      const float w = strategy == LightStrategy::Mis ? power_heuristic(light.pdf, f.pdf) : 1.0f;
      out.lit = true;
      out.light_direction = light.direction;
      out.light_weight = f.value * (w / light.pdf);
    }
  }
  float u1 = 0.0f, u2 = 0.0f;
  sobol_pair(key, bounce, 0, u1, u2);
  out.continues = sample(bsdf, wo, u1, u2, uniform_float(key, bounce, 3), out.next);
  return out;
}

}  // namespace envmap
