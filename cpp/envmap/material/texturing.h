#pragma once
/// Texture lookups and the OpenGL texture environment (material.h states the conventions).

#include "envmap/core/types.h"
#include "envmap/image/image.h"
#include "envmap/material/material.h"

namespace envmap {

/// Bilinear RGBA of `texture` at (s, t): (0, 0) the bottom-left corner of the image, t = 1 the
/// top row, texel (i, j) centred at s = (i + 0.5)/W, t = 1 - (j + 0.5)/H. `repeat` wraps both
/// coordinates (GL_REPEAT), otherwise they clamp to the edge texels (GL_CLAMP_TO_EDGE).
/// Channels: 1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA; alpha is 1 without one.
/// Non-finite (s, t) read texel (0, 0)'s neighbourhood rather than faulting.
Vec4 sample_texture(const Image& texture, Vec2 st, bool repeat);

/// The texture environment: Cf the lit fragment colour, ct the texture RGBA, cc the blend
/// colour (GL_TEXTURE_ENV_COLOR). See TexEnv.
inline Color apply_tex_env(TexEnv mode, const Color& cf, const Vec4& ct, const Color& cc) {
  const Color rgb(ct);
  switch (mode) {
    case TexEnv::Modulate:
      return cf * rgb;
    case TexEnv::Decal:
      return cf * (1.0f - ct.a) + rgb * ct.a;
    case TexEnv::Blend:
      return cf * (Color(1.0f) - rgb) + cc * rgb;
  }
  return cf;
}

/// GL_SPHERE_MAP texture coordinates (docs/conventions.md) of a vertex at eye-space `eye_position`
/// (not the origin) with unit eye-space normal `eye_normal`: r = u - 2 n (n.u), u = unit
/// vector eye -> point; (s, t) = spheremap_st(r).
Vec2 sphere_map_texgen(const Vec3& eye_position, const Vec3& eye_normal);

}  // namespace envmap
