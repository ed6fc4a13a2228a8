#pragma once
/// The non-delta BSDFs the ray tracer samples: GGX rough conductor (RoughMirror), GGX rough
/// dielectric after Walter et al. 2007 (RoughGlass), and Lambert (Diffuse / Phong lit by the
/// environment), evaluated, sampled and given a pdf, all in world space about the shading normal.
///
/// Directions are unit and point AWAY from the surface: `wo` toward where the ray came from
/// (-incident), `wi` toward where light arrives from. The normal faces wo's side (optics.h's
/// normal facing against the incident ray). eval() returns f(wo, wi) |cos theta_i| (the
/// integrand's BSDF part), sample() the Monte Carlo weight f |cos theta_i| / pdf, so a path
/// multiplies its throughput by it. With the microfacet terms of microfacet.h:
///   conductor reflection: f = tint F(o.h) D(h) G2(o, i) / (4 |o.z| |i.z|),  h = normalize(o + i),
///     F = 1, or fresnel_conductor() of the complex index eta + i k.
///   dielectric, relative index eta = n(far side) / n(wo's side):
///     reflection (i.z > 0): as the conductor with F the dielectric Fresnel (optics.h fresnel()),
///     transmission (i.z < 0): h = normalize(o + eta i) turned to +z,
///       f = tint (1 - F(o.h)) D(h) G2 eta^2 |i.h| |o.h| / (|o.z| |i.z| (o.h + eta i.h)^2)
///     (light's radiance is NOT scaled by 1/eta^2 on crossing, as smooth Glass in the ray tracer:
///     the same for a closed object in vacuum, which every path leaves as it entered).
/// Sampling draws h from the visible normals D_o (microfacet.h) and reflects, or for the
/// dielectric reflects with probability F and refracts otherwise, so the weight is
/// G2 / G1(o) (times tint and, for the conductor, F). A sample whose direction ends on the wrong
/// side of the macro-surface returns false: the single-scattering model's energy loss.

#include "envmap/core/types.h"

namespace envmap {

enum class BsdfKind { Lambert, RoughConductor, RoughDielectric };

struct RoughBsdf {
  BsdfKind kind = BsdfKind::Lambert;
  Vec3 normal{0.0f, 0.0f, 1.0f};  ///< unit shading normal on wo's side
  float alpha = 0.0f;             ///< GGX alpha (> 0) for the microfacet kinds
  float eta = 1.0f;               ///< RoughDielectric: n(far side) / n(wo's side)
  bool conductor_fresnel = false;  ///< RoughConductor: use (eta_c, k_c), else F = 1
  Color eta_c{1.0f}, k_c{0.0f};
  Color tint{1.0f};               ///< Lambert: the albedo; conductor: the reflectance tint
  Color transmission_tint{1.0f};  ///< RoughDielectric: multiplies transmitted light
};

/// f(wo, wi) |cos theta_i| and the density sample() draws wi with (per solid angle).
struct BsdfValue {
  Color value{0.0f};
  float pdf = 0.0f;
};

struct BsdfSample {
  Vec3 direction{0.0f};  ///< wi
  Color weight{0.0f};    ///< f |cos theta_i| / pdf
  float pdf = 0.0f;      ///< may be +infinity (a delta: index-matched transmission)
  bool transmitted = false;
};

BsdfValue evaluate(const RoughBsdf& bsdf, const Vec3& wo, const Vec3& wi);

/// Draws wi from uniform numbers u1, u2 (the microfacet normal or the cosine-weighted
/// direction) and u3 (reflection or transmission). False when the sample is lost (see above).
bool sample(const RoughBsdf& bsdf, const Vec3& wo, float u1, float u2, float u3, BsdfSample& out);

}  // namespace envmap
