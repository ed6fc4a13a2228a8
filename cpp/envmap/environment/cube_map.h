#pragma once
/// A cube map: six N x N faces in the order +X, -X, +Y, -Y, +Z, -Z, addressed exactly as the
/// OpenGL cube-map table (mapping.h), stored in one contiguous face-major buffer
/// (6 x N x N x channels floats, rows top-down: the memory of a numpy (6, N, N, C) array).
/// Bilinear and trilinear reads are seamless across face edges and corners (sampling.h).

#include <array>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "envmap/core/float_buffer.h"
#include "envmap/environment/area_filter.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/finite.h"

namespace envmap {

class CubeMap final : public EnvironmentMap {
 public:
  /// `faces` holds 6 * size * size * channels floats as described above; size >= 1,
  /// channels 1..4. Throws InvalidArgument otherwise, and for NaN or infinite values unless
  /// `check` says they were just checked (finite.h).
  CubeMap(int size, int channels, FloatBuffer faces, FiniteCheck check = FiniteCheck::Check);
  /// Six square images of equal size and channel count, in face order. Throws
  /// InvalidArgument naming the first face that differs.
  explicit CubeMap(const std::array<Image, 6>& faces);

  Layout layout() const override { return Layout::Cube; }
  int mip_levels() const override { return m_levels; }
  void build_mip_levels() const override { level(1); }
  int channels() const override { return m_channels; }
  int size() const { return m_size; }
  /// The 6 N N C floats of level 0.
  const float* data() const { return m_texels->data.data(); }
  /// A copy of one face of level 0 as an image (row 0 is t = 0).
  Image face_image(int face) const;
  /// Mip level l in [0, mip_levels()): faces of max(1, N >> l); built on first use (thread-safe).
  const CubeLevel& level(int l) const;

  /// texel_angle_at(dir) (environment_map.h) is (2/N) / (1 + sc^2 + tc^2)^(3/4) at dir's texel;
  /// texel_angle() is the face-centre value 2/N.
  float texel_angle() const override { return 2.0f / float(m_size); }

 protected:
  void map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const override;
  void map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const override;
  float map_texel_angle_at(const Vec3& dir) const override;
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<CubeMap>(*this); }

 private:
  /// The Area read at (s, t) of `face` for a cone of apex angle cone_angle (area_filter.h).
  template <int C>
  void area_at(int face, Vec2 st, float cone_angle, float* out) const;
  template <int C>
  void sample_at(int face, Vec2 st, Filter filter, float lod, float* out) const;
  const CubeLevel& level_view(int l) const {
    if (l <= 0) return *m_texels->level0;
    level(l);  // builds once
    return *m_texels->view[std::size_t(l < m_levels ? l : m_levels - 1)];
  }

  /// Level 0 and its mips, shared by every transformed view of the map.
  struct Texels {
    FloatBuffer data;
    std::unique_ptr<CubeLevel> level0;
    mutable std::once_flag mips_once;
    mutable std::vector<std::unique_ptr<CubeLevel>> mips;  // levels 1..
    mutable std::array<const CubeLevel*, 32> view{};
    std::array<LazySummedAreaTable, 6> area;  // per face of level 0, for Filter::Area
  };
  int m_size, m_channels, m_levels;
  std::shared_ptr<Texels> m_texels;
};

}  // namespace envmap
