#include "envmap/environment/cube_map.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/mapping.h"
#include "envmap/image/finite.h"

namespace envmap {

CubeMap::CubeMap(int size, int channels, FloatBuffer faces, FiniteCheck check)
    : m_size(size), m_channels(channels), m_texels(std::make_shared<Texels>()) {
  FloatBuffer& faces_in = m_texels->data;
  faces_in = std::move(faces);
  if (size < 1 || channels < 1 || channels > kMaxMapChannels) {
    throw InvalidArgument(concat("cube map: expected face size >= 1 and 1 to ", kMaxMapChannels,
                                 " channels, got size ", size, ", channels ", channels));
  }
  const std::size_t expected = 6 * std::size_t(size) * std::size_t(size) * std::size_t(channels);
  if (faces_in.size() != expected) {
    throw InvalidArgument(concat("cube map: expected 6 x ", size, " x ", size, " x ", channels, " = ",
                                 expected, " floats, got ", faces_in.size()));
  }
  const NonFinite found =
      check == FiniteCheck::Check ? find_non_finite(faces_in.data(), faces_in.size()) : NonFinite{};
  if (found.count() > 0) {
    const std::size_t c = std::size_t(channels), n = std::size_t(size), texel = found.first / c;
    throw InvalidArgument(concat("cube map: ", describe(found, faces_in.size()), "; the first is face ",
                                 kCubeFaceNames[texel / (n * n)], " pixel (x ", texel % n, ", y ",
                                 texel / n % n, ") channel ", found.first % c, " = ", found.first_value));
  }
  m_levels = mip_level_count(size, size);
  m_texels->level0 = std::make_unique<CubeLevel>(faces_in.data(), size, channels);
}

namespace {
FloatBuffer gather_faces(const std::array<Image, 6>& faces) {
  const Image& first = faces[0];
  for (int f = 0; f < 6; ++f) {
    const Image& face = faces[std::size_t(f)];
    if (face.empty() || face.width() != face.height() || face.width() != first.width() ||
        face.channels() != first.channels()) {
      throw InvalidArgument(concat("cube map: faces must be square, of equal size and channel count; face ",
                                   kCubeFaceNames[f], " is ", face.width(), "x", face.height(), "x",
                                   face.channels(), ", face +X is ", first.width(), "x", first.height(), "x",
                                   first.channels()));
    }
  }
  FloatBuffer data;
  data.reserve(6 * first.size());
  for (const Image& face : faces) data.insert(data.end(), face.data(), face.data() + face.size());
  return data;
}
}  // namespace

CubeMap::CubeMap(const std::array<Image, 6>& faces)
    : CubeMap(faces[0].width(), faces[0].channels(), gather_faces(faces)) {}

Image CubeMap::face_image(int face) const {
  if (face < 0 || face > 5) throw InvalidArgument(concat("cube face must be 0..5, got ", face));
  Image image(m_size, m_size, m_channels);
  const float* src = data() + std::size_t(face) * image.size();
  std::copy(src, src + image.size(), image.data());
  return image;
}

const CubeLevel& CubeMap::level(int l) const {
  Texels& t = *m_texels;
  if (l <= 0) return *t.level0;
  std::call_once(t.mips_once, [this, &t] {
    t.view[0] = t.level0.get();
    for (int k = 1; k < m_levels; ++k) {
      const CubeLevel& prev = *t.view[std::size_t(k - 1)];
      std::vector<float> texels = cube_downsample(prev.texels(), prev.size(), m_channels);
      t.mips.push_back(
          std::make_unique<CubeLevel>(nullptr, std::max(1, prev.size() / 2), m_channels, std::move(texels)));
      t.view[std::size_t(k)] = t.mips.back().get();
    }
  });
  return *t.view[std::size_t(std::min(l, m_levels - 1))];
}

template <int C>
void CubeMap::sample_at(int face, Vec2 st, Filter filter, float lod, float* out) const {
  auto read = [&](int l, float* dst) {
    const CubeLevel& lvl = level_view(l);
    if (filter == Filter::Nearest) {
      lvl.nearest<C>(face, st.x, st.y, dst);
    } else {
      lvl.bilinear<C>(face, st.x, st.y, dst);
    }
  };
  if (filter == Filter::Trilinear) {
    trilinear<C>(lod, m_levels, read, out);
  } else {
    read(level_of(lod, m_levels), out);
  }
}

template <int C>
void CubeMap::area_at(int face, Vec2 st, float cone_angle, float* out) const {
  TexelRect rect;
  if (!cube_area_footprint(st.x, st.y, cone_angle, m_size, rect)) {
    m_texels->level0->bilinear<C>(face, st.x, st.y, out);
    return;
  }
  cube_area_average(m_texels->area, data(), m_size, C, face, rect, out);
}

void CubeMap::map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
  if (filter == Filter::Area) {  // the cone the lod stands for (area_filter.h)
    map_cone_into(dir, filter, map_texel_angle_at(dir) * std::exp2(lod), out);
    return;
  }
  if (!valid_direction(dir)) {
    std::fill(out, out + m_channels, 0.0f);
    return;
  }
  const CubeCoord<float> cc = cube_face_uv(dir);
  with_channels(m_channels, [&](auto c) { sample_at<decltype(c)::value>(cc.face, cc.st, filter, lod, out); });
}

void CubeMap::map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
  if (!valid_direction(dir)) {
    std::fill(out, out + m_channels, 0.0f);
    return;
  }
  const CubeCoord<float> cc = cube_face_uv(dir);
  if (filter == Filter::Area) {
    with_channels(m_channels, [&](auto c) { area_at<decltype(c)::value>(cc.face, cc.st, cone_angle, out); });
    return;
  }
  float lod = 0.0f;
  if (filter == Filter::Trilinear) {
    const float angle = cube_texel_angle(m_size, 2.0f * cc.st.x - 1.0f, 2.0f * cc.st.y - 1.0f);
    lod = lod_from_cone(cone_angle, angle, m_levels);
  }
  with_channels(m_channels, [&](auto c) { sample_at<decltype(c)::value>(cc.face, cc.st, filter, lod, out); });
}

float CubeMap::map_texel_angle_at(const Vec3& dir) const {
  if (!valid_direction(dir)) return texel_angle();
  const CubeCoord<float> cc = cube_face_uv(dir);
  return cube_texel_angle(m_size, 2.0f * cc.st.x - 1.0f, 2.0f * cc.st.y - 1.0f);
}

}  // namespace envmap
