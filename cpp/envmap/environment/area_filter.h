#pragma once
/// The "area" filter (Greene 1986's prefiltered environment maps): a lookup averages the map
/// over the axis-aligned texel rectangle its cone covers, read from summed-area tables
/// (summed_area.h) built once, on first need, per lat-long map and per cube face. Lat-long and
/// cube maps only: flat projections (sphere, angular, fisheye) reject it (environment_map.h's
/// check_filter), as their texel space bends the footprint too far from any rectangle.
///
/// FOOTPRINT of a cone of full apex angle c around the looked-up direction, h = c / 2:
///   lat-long at (u, v), theta = pi v, texel coordinates (x, y) = (u W, v H):
///     rows     y in [v H - hy, v H + hy],  hy = (h / pi) H, clamped to [0, H] (at a pole the
///              average is over the rows that exist);
///     columns  x in [u W - hx, u W + hx],  hx = (dphi / 2 pi) W, wrapping in longitude, where
///              dphi = min(pi, h / sin_min) and sin_min = min(sin(max(theta - h, 0)),
///              sin(min(theta + h, pi))): the 1 / sin(theta) growth of a cone's longitude
///              extent, taken at the rectangle's row nearest a pole so that dphi reaches pi
///              (every column) exactly when the cone reaches the pole: continuous in theta.
///   cube at (s, t) of a face, (sc, tc) = (2 s - 1, 2 t - 1), L2 = 1 + sc^2 + tc^2, texel
///     coordinates (s N, t N): half-extents hx = h L2 / sqrt(1 + tc^2) N / 2 and
///     hy = h L2 / sqrt(1 + sc^2) N / 2 (the angle per unit sc and tc of the gnomonic face at
///     that point, to first order). The part of the rectangle beyond an edge of the face is SPLIT
///     onto the neighbouring face: a strip as deep (in texels) as the overhang, along the shared
///     edge over the same span, so lookups on both sides of an edge average the same texels and
///     the filter is seamless (clamping at the edge would average only one side's texels and
///     jump there). Parts beyond two edges at once (a cube corner, where only three faces meet)
///     are dropped; overhangs are clamped to one face's depth.
///   Each half-extent is at least 0.5 texel. When both are (sub-texel footprints) the lookup is
///   the bilinear read of level 0, which is what the box average of a 1 x 1 rectangle
///   interpolates (summed_area.h), so the filter is continuous at the changeover.
///   A lookup by lod (sample_lod) stands for the cone c = texel angle * 2^lod (mapping.h's texel
///   angles, the inverse of trilinear's lod = log2(c / texel angle)).

#include <array>
#include <atomic>
#include <memory>
#include <mutex>

#include "envmap/environment/summed_area.h"

namespace envmap {

/// A summed-area table built on first use, once, thread-safely (a failed build, e.g. over the
/// memory budget, throws and is tried again by the next lookup).
class LazySummedAreaTable {
 public:
  LazySummedAreaTable() = default;
  LazySummedAreaTable(const LazySummedAreaTable&) = delete;
  LazySummedAreaTable& operator=(const LazySummedAreaTable&) = delete;
  /// The table of the image (as SummedAreaTable's constructor); the same arguments every call.
  const SummedAreaTable& get(const float* texels, int width, int height, int channels) const;

 private:
  mutable std::mutex m_mutex;
  mutable std::atomic<const SummedAreaTable*> m_ready{nullptr};
  mutable std::unique_ptr<const SummedAreaTable> m_table;
};

/// A rectangle in texel coordinates (texel (i, j) covers [i, i + 1) x [j, j + 1)).
struct TexelRect {
  double x0, y0, x1, y1;
};

/// The lat-long footprint above of a cone at (u, v) of a width x height map; false (rect
/// untouched) when it is sub-texel.
bool latlong_area_footprint(float u, float v, float cone_angle, int width, int height, TexelRect& rect);
/// The cube footprint above at (s, t) of a face of n x n texels; false when sub-texel.
bool cube_area_footprint(float s, float t, float cone_angle, int n, TexelRect& rect);

/// The face across edge `edge` (0: s = 0, 1: s = 1, 2: t = 0, 3: t = 1) of `face`, the edge of
/// that face it meets, and whether the coordinate along the edge runs the other way there.
struct CubeNeighbour {
  int face, edge;
  bool flipped;
};
const CubeNeighbour& cube_neighbour(int face, int edge);

/// Box average over `rect` on `face` of the cube whose level 0 is `texels` (6 n n channels
/// floats, face-major), split across the face edges as described above; `tables` are the
/// faces' lazy tables. Writes channels floats.
void cube_area_average(const std::array<LazySummedAreaTable, 6>& tables, const float* texels, int n, int channels,
                       int face, const TexelRect& rect, float* out);

}  // namespace envmap
