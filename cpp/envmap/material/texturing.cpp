#include "envmap/material/texturing.h"

#include <algorithm>
#include <cmath>

#include "envmap/environment/mapping.h"
#include "envmap/material/optics.h"

namespace envmap {
namespace {

int wrap(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

Vec4 texel(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  switch (image.channels()) {
    case 1:
      return {p[0], p[0], p[0], 1.0f};
    case 2:
      return {p[0], p[0], p[0], p[1]};
    case 3:
      return {p[0], p[1], p[2], 1.0f};
    default:
      return {p[0], p[1], p[2], p[3]};
  }
}

}  // namespace

Vec4 sample_texture(const Image& texture, Vec2 st, bool repeat) {
  const int w = texture.width(), h = texture.height();
  if (!std::isfinite(st.x)) st.x = 0.0f;
  if (!std::isfinite(st.y)) st.y = 0.0f;
  if (repeat) {  // keep the coordinates small so float texel positions stay exact
    st.x -= std::floor(st.x);
    st.y -= std::floor(st.y);
  }
  // Clamped to one texel beyond the edges so the integer conversion below cannot overflow.
  const float x = std::clamp(st.x * float(w) - 0.5f, -1.0f, float(w));
  const float y = std::clamp((1.0f - st.y) * float(h) - 0.5f, -1.0f, float(h));
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  int x0 = int(fx), y0 = int(fy), x1 = x0 + 1, y1 = y0 + 1;
  if (repeat) {
    x0 = wrap(x0, w), x1 = wrap(x1, w), y0 = wrap(y0, h), y1 = wrap(y1, h);
  } else {
    x0 = std::clamp(x0, 0, w - 1), x1 = std::clamp(x1, 0, w - 1);
    y0 = std::clamp(y0, 0, h - 1), y1 = std::clamp(y1, 0, h - 1);
  }
  const Vec4 top = glm::mix(texel(texture, x0, y0), texel(texture, x1, y0), ax);
  const Vec4 bottom = glm::mix(texel(texture, x0, y1), texel(texture, x1, y1), ax);
  return glm::mix(top, bottom, ay);
}

Vec2 sphere_map_texgen(const Vec3& eye_position, const Vec3& eye_normal) {
  return spheremap_st(reflect(glm::normalize(eye_position), eye_normal));
}

}  // namespace envmap
