#include "envmap/material/material.h"

#include <cmath>

#include "envmap/core/error.h"

namespace envmap {
namespace {

void check_color(const Color& c, const char* what, const char* field) {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(c[k]) && c[k] >= 0.0f)) {
      throw InvalidArgument(
          concat(what, ".", field, " must be finite and >= 0, got (", c.r, ", ", c.g, ", ", c.b, ")"));
    }
  }
}

struct Validator {
  const char* what;
  void operator()(const Mirror& m) const { check_color(m.tint, what, "tint"); }
  void operator()(const Glass& g) const {
    if (!(std::isfinite(g.ior) && g.ior > 0.0f)) {
      throw InvalidArgument(concat(what, ".ior must be finite and > 0, got ", g.ior));
    }
    check_color(g.tint, what, "tint");
    check_color(g.absorption, what, "absorption");
  }
  void operator()(const Phong& p) const {
    check_color(p.color, what, "color");
    check_color(p.specular, what, "specular");
    check_color(p.blend_color, what, "blend_color");
    if (!(std::isfinite(p.shininess) && p.shininess >= 0.0f && p.shininess <= 128.0f)) {
      throw InvalidArgument(concat(what, ".shininess must be in [0, 128], got ", p.shininess));
    }
    if (p.texture && (p.texture->empty() || p.texture->channels() > 4)) {
      throw InvalidArgument(concat(what, ".texture must be a non-empty image with 1 to 4 channels, got ",
                                   p.texture->channels(), " channels"));
    }
  }
  void operator()(const Diffuse& d) const { check_color(d.color, what, "color"); }
  void operator()(const Emissive& e) const { check_color(e.color, what, "color"); }
  void operator()(const RoughMirror& m) const {
    check_alpha(m.alpha);
    check_color(m.tint, what, "tint");
    if (!m.conductor_fresnel) return;
    check_color(m.k, what, "k");
    for (int c = 0; c < 3; ++c) {
      if (!(std::isfinite(m.eta[c]) && m.eta[c] > 0.0f)) {
        throw InvalidArgument(
            concat(what, ".eta must be finite and > 0, got (", m.eta.r, ", ", m.eta.g, ", ", m.eta.b, ")"));
      }
    }
  }
  void operator()(const RoughGlass& g) const {
    if (!(std::isfinite(g.ior) && g.ior > 0.0f)) {
      throw InvalidArgument(concat(what, ".ior must be finite and > 0, got ", g.ior));
    }
    check_alpha(g.alpha);
    check_color(g.tint, what, "tint");
  }
  void check_alpha(float alpha) const {
    if (!(std::isfinite(alpha) && alpha >= 0.0f)) {
      throw InvalidArgument(concat(what, ".alpha must be finite and >= 0, got ", alpha));
    }
  }
};

}  // namespace

void validate(const Material& material, const char* what) { std::visit(Validator{what}, material); }


void validate(const Light& light, const char* what) {
  const Vec3& p = light.position;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
    throw InvalidArgument(concat(what, ".position must be finite"));
  }
  check_color(light.ambient, what, "ambient");
  check_color(light.diffuse, what, "diffuse");
  check_color(light.specular, what, "specular");
}

}  // namespace envmap
