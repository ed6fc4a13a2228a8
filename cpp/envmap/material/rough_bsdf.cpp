#include "envmap/material/rough_bsdf.h"

#include <algorithm>
#include <cmath>

#include "envmap/material/microfacet.h"
#include "envmap/material/optics.h"

namespace envmap {
namespace {

Color conductor_reflectance(const RoughBsdf& b, float cos_h) {
  return b.conductor_fresnel ? b.tint * fresnel_conductor(cos_h, b.eta_c, b.k_c) : b.tint;
}

// The transmission half vector normalize(o + eta i), turned to +z; false when it is degenerate.
bool transmission_half(const Vec3& o, const Vec3& i, float eta, Vec3& h) {
  const Vec3 v = o + eta * i;
  const float len = glm::length(v);
  if (!(len > 0.0f)) return false;
  h = v / len;
  if (h.z < 0.0f) h = -h;
  return true;
}

BsdfValue evaluate_local(const RoughBsdf& b, const Vec3& o, const Vec3& i) {
  BsdfValue out;
  if (o.z <= 0.0f) return out;
  if (b.kind == BsdfKind::Lambert) {
    if (i.z <= 0.0f) return out;
    out.value = b.tint * (i.z / kPi);
    out.pdf = i.z / kPi;
    return out;
  }
  const float a = b.alpha;
  if (i.z > 0.0f) {  // reflection
    const Vec3 h = glm::normalize(o + i);
    const float oh = glm::dot(o, h);
    if (oh <= 0.0f) return out;
    const float d = ggx_d(h, a), g2 = ggx_g2(o, i, a);
    const float reflect_pdf = ggx_visible_pdf(o, h, a) / (4.0f * oh);
    if (b.kind == BsdfKind::RoughConductor) {
      out.value = conductor_reflectance(b, oh) * (d * g2 / (4.0f * o.z));
      out.pdf = reflect_pdf;
    } else {
      const float f = fresnel(oh, 1.0f, b.eta);
      out.value = Color(f * d * g2 / (4.0f * o.z));
      out.pdf = f * reflect_pdf;
    }
    return out;
  }
  if (b.kind != BsdfKind::RoughDielectric || i.z == 0.0f) return out;
  Vec3 h;
  if (!transmission_half(o, i, b.eta, h)) return out;
  const float oh = glm::dot(o, h), ih = glm::dot(i, h);
  if (oh <= 0.0f || ih >= 0.0f) return out;  // o and i on the microfacet's two sides
  const float f = fresnel(oh, 1.0f, b.eta);
  const float denom = oh + b.eta * ih;
  if (f >= 1.0f || denom == 0.0f) return out;
  const float jacobian = b.eta * b.eta * -ih / (denom * denom);  // d omega_h / d omega_i
  const float d = ggx_d(h, a), g2 = ggx_g2(o, i, a);
  out.value = b.transmission_tint * ((1.0f - f) * d * g2 * oh * jacobian / o.z);
  out.pdf = (1.0f - f) * ggx_visible_pdf(o, h, a) * jacobian;
  return out;
}

}  // namespace

BsdfValue evaluate(const RoughBsdf& bsdf, const Vec3& wo, const Vec3& wi) {
  const LocalFrame frame(bsdf.normal);
  return evaluate_local(bsdf, frame.to_local(wo), frame.to_local(wi));
}

bool sample(const RoughBsdf& b, const Vec3& wo, float u1, float u2, float u3, BsdfSample& out) {
  const LocalFrame frame(b.normal);
  const Vec3 o = frame.to_local(wo);
  if (o.z <= 0.0f) return false;
  if (b.kind == BsdfKind::Lambert) {  // cosine-weighted: a uniform disk lifted to the hemisphere
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const Vec3 i(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1)));
    if (i.z <= 0.0f) return false;
    out = {frame.to_world(i), b.tint, i.z / kPi, false};
    return true;
  }
  const float a = b.alpha;
  const Vec3 h = sample_visible_normal(o, a, u1, u2);
  const float oh = glm::dot(o, h);
  if (oh <= 0.0f) return false;
  const float visible_pdf = ggx_visible_pdf(o, h, a);
  const float f = b.kind == BsdfKind::RoughDielectric ? fresnel(oh, 1.0f, b.eta) : 1.0f;
  if (b.kind == BsdfKind::RoughConductor || u3 < f) {
    const Vec3 i = reflect(-o, h);
    if (i.z <= 0.0f) return false;
    const float g = ggx_g2(o, i, a) / ggx_g1(o, a);
    const float reflect_pdf = visible_pdf / (4.0f * oh);
    if (b.kind == BsdfKind::RoughConductor) {
      out = {frame.to_world(i), conductor_reflectance(b, oh) * g, reflect_pdf, false};
    } else {
      out = {frame.to_world(i), Color(g), f * reflect_pdf, false};
    }
    return true;
  }
  const Refraction<float> t = refract(-o, h, 1.0f / b.eta);
  if (t.tir || t.direction.z >= 0.0f) return false;
  const Vec3& i = t.direction;
  const float ih = glm::dot(i, h);
  const float denom = oh + b.eta * ih;
  const float jacobian = denom != 0.0f ? b.eta * b.eta * -ih / (denom * denom) : INFINITY;
  out = {frame.to_world(i), b.transmission_tint * (ggx_g2(o, i, a) / ggx_g1(o, a)),
         (1.0f - f) * visible_pdf * jacobian, true};
  return true;
}

}  // namespace envmap
