#include "envmap/environment/prefilter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "envmap/core/error.h"
#include "envmap/core/float_buffer.h"
#include "envmap/core/object_cache.h"
#include "envmap/core/parallel.h"
#include "envmap/core/rng.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/fast_latlong.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/padded_cube.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/image.h"
#include "envmap/material/microfacet.h"

namespace envmap {

double alpha_for_level(double level, int levels) {
  if (levels <= 1) return 0.0;
  const double r = std::clamp(level / double(levels - 1), 0.0, 1.0);
  return r * r;
}

double level_for_alpha(double alpha, int levels) {
  if (levels <= 1 || !(alpha > 0.0)) return 0.0;
  return std::sqrt(std::min(alpha, 1.0)) * double(levels - 1);
}

PrefilteredMap::PrefilteredMap(std::vector<std::shared_ptr<const EnvironmentMap>> levels)
    : m_levels(std::move(levels)) {
  if (m_levels.empty()) throw InvalidArgument("PrefilteredMap: expected at least one level");
  for (const auto& level : m_levels) {
    if (!level) throw InvalidArgument("PrefilteredMap: a level is null");
    if (level->layout() != m_levels.front()->layout() || level->channels() != m_levels.front()->channels()) {
      throw InvalidArgument("PrefilteredMap: every level must have the layout and channels of level 0");
    }
  }
}

const std::shared_ptr<const EnvironmentMap>& PrefilteredMap::level(int k) const {
  if (k < 0 || k >= levels()) {
    throw InvalidArgument(concat("level: expected 0 <= level < ", levels(), ", got ", k));
  }
  return m_levels[std::size_t(k)];
}

void PrefilteredMap::lookup_into(const Vec3& dir, float alpha, float* out) const {
  const double lod = level_for_alpha(double(alpha), levels());
  const int l = std::min(int(lod), levels() - 1);
  const float w = float(lod - double(l));
  m_levels[std::size_t(l)]->sample_lod_into(dir, Filter::Bilinear, 0.0f, out);
  if (w > 0.0f && l + 1 < levels()) {
    float next[kMaxMapChannels];
    m_levels[std::size_t(l + 1)]->sample_lod_into(dir, Filter::Bilinear, 0.0f, next);
    for (int c = 0; c < channels(); ++c) out[c] += w * (next[c] - out[c]);
  }
}

Color PrefilteredMap::lookup(const Vec3& dir, float alpha) const {
  float v[kMaxMapChannels] = {};
  lookup_into(dir, alpha, v);
  return channels() >= 3 ? Color(v[0], v[1], v[2]) : Color(v[0]);
}

namespace {

// One GGX sample of a level, in the local frame of the texel's direction (+z = N = V = R):
// the reflected direction, its weight n.l, and the source mip levels it reads (lod0 and
// lod0 + 1 blended by frac).
struct LobeSample {
  Vec3 l;
  float weight;
  int lod0;
  float frac;
};

// The header's Hammersley half vectors for roughness alpha, those whose l is above the horizon,
// with the filtered-importance-sampling lod for source texels of solid angle texel_omega.
std::vector<LobeSample> lobe_samples(double alpha, int count, double texel_omega, int source_levels, bool filtered,
                                     double& weight_sum) {
  std::vector<LobeSample> samples;
  samples.reserve(std::size_t(count));
  weight_sum = 0.0;
  const double a2 = alpha * alpha;
  for (int i = 0; i < count; ++i) {
    const double u1 = (double(i) + 0.5) / double(count);
    const double u2 = double(reverse_bits(std::uint32_t(i))) * 0x1p-32;
    const double cos2 = (1.0 - u1) / (1.0 + (a2 - 1.0) * u1);
    const double cos_h = std::sqrt(cos2), sin_h = std::sqrt(std::max(0.0, 1.0 - cos2));
    const double phi = 2.0 * kPiD * u2;
    const DVec3 h{sin_h * std::cos(phi), sin_h * std::sin(phi), cos_h};
    const DVec3 l = 2.0 * cos_h * h - DVec3{0.0, 0.0, 1.0};
    if (!(l.z > 0.0)) continue;
    const double denom = cos2 * (a2 - 1.0) + 1.0;
    const double d = a2 / (kPiD * denom * denom);
    const double sample_omega = 4.0 / (double(count) * d);  // 1 / (N pdf), pdf = D / 4
    double lod = filtered ? 0.5 * std::log2(sample_omega / texel_omega) + 1.0 : 0.0;
    lod = std::clamp(lod, 0.0, double(source_levels - 1));
    const int lod0 = std::min(int(lod), source_levels - 1);
    samples.push_back({Vec3(glm::normalize(l)), float(l.z), lod0, float(lod - double(lod0))});
    weight_sum += l.z;
  }
  return samples;
}

// The lobe-filtered radiance around unit direction n.
template <int C, typename Source>
void filter_texel(const Source& source, const std::vector<LobeSample>& samples, double weight_sum,
                  const Vec3& n, float* out) {
  const LocalFrame frame(n);
  double acc[C] = {};
  for (const LobeSample& s : samples) {
    const auto coord = source.locate(frame.to_world(s.l));  // once for both levels
    float a[C];
    source.read(s.lod0, coord, a);
    if (s.frac > 0.0f) {
      float b[C];
      source.read(s.lod0 + 1, coord, b);
      for (int c = 0; c < C; ++c) a[c] += s.frac * (b[c] - a[c]);
    }
    for (int c = 0; c < C; ++c) acc[c] += double(s.weight) * double(a[c]);
  }
  for (int c = 0; c < C; ++c) out[c] = float(acc[c] / weight_sum);
}

// Four channels (a padded cube's texel), SSE2 where the compiler targets it (every x86-64),
// else plain floats; the same IEEE operations either way.
struct Float4 {
#if defined(__SSE2__)
  __m128 v;
  static Float4 load(const float* p) { return {_mm_loadu_ps(p)}; }
  static Float4 splat(float x) { return {_mm_set1_ps(x)}; }
  Float4 operator+(const Float4& o) const { return {_mm_add_ps(v, o.v)}; }
  Float4 operator-(const Float4& o) const { return {_mm_sub_ps(v, o.v)}; }
  Float4 operator*(const Float4& o) const { return {_mm_mul_ps(v, o.v)}; }
#else
  float v[4];
  static Float4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
  static Float4 splat(float x) { return {{x, x, x, x}}; }
  template <typename Op>
  Float4 apply(const Float4& o, Op op) const {
    return {{op(v[0], o.v[0]), op(v[1], o.v[1]), op(v[2], o.v[2]), op(v[3], o.v[3])}};
  }
  Float4 operator+(const Float4& o) const { return apply(o, [](float a, float b) { return a + b; }); }
  Float4 operator-(const Float4& o) const { return apply(o, [](float a, float b) { return a - b; }); }
  Float4 operator*(const Float4& o) const { return apply(o, [](float a, float b) { return a * b; }); }
#endif
};

// acc[0..3] += double(w) * double(a[c]) (what the plain estimator sums, in double).
struct Double4 {
#if defined(__SSE2__)
  __m128d lo = _mm_setzero_pd(), hi = _mm_setzero_pd();
  void add(double w, const Float4& a) {
    const __m128d ww = _mm_set1_pd(w);
    lo = _mm_add_pd(lo, _mm_mul_pd(ww, _mm_cvtps_pd(a.v)));
    hi = _mm_add_pd(hi, _mm_mul_pd(ww, _mm_cvtps_pd(_mm_movehl_ps(a.v, a.v))));
  }
  void store(double* out) const {
    _mm_storeu_pd(out, lo);
    _mm_storeu_pd(out + 2, hi);
  }
#else
  double v[4] = {};
  void add(double w, const Float4& a) {
    for (int c = 0; c < 4; ++c) v[c] += w * double(a.v[c]);
  }
  void store(double* out) const {
    for (int c = 0; c < 4; ++c) out[c] = v[c];
  }
#endif
};

// CubeLevel::bilinear's arithmetic on a padded level (row: floats per padded row).
inline Float4 bilerp(const float* p00, std::size_t row, float fx, float fy) {
  const Float4 a = Float4::load(p00), b = Float4::load(p00 + 4);
  const Float4 c = Float4::load(p00 + row), d = Float4::load(p00 + row + 4);
  const Float4 wx = Float4::splat(fx);
  const Float4 top = a + wx * (b - a), bottom = c + wx * (d - c);
  return top + Float4::splat(fy) * (bottom - top);
}

// A cube source: its levels as they are (for level 0 resampled) and padded (for the lobes).
template <int C>
struct CubeSource {
  std::vector<const CubeLevel*> levels;
  PaddedCube padded;
  explicit CubeSource(const CubeMap& map) : padded(map) {
    for (int l = 0; l < map.mip_levels(); ++l) levels.push_back(&map.level(l));
  }
  using Coord = CubeCoord<float>;
  Coord locate(const Vec3& d) const { return cube_face_uv(d); }
  void read(int level, const Coord& c, float* out) const {
    levels[std::size_t(level)]->template bilinear<C>(c.face, c.st.x, c.st.y, out);
  }

  // A level's lobe samples as arrays, padded with copies of the last real one to a multiple of
  // kBatch so that the per-batch loops have a fixed trip count (the compiler vectorises them).
  static constexpr int kBatch = 16;
  struct Lobe {
    int count = 0;
    double weight_sum = 0.0;
    std::vector<float> x, y, z, weight, frac;
    std::vector<int> size0, size1, offset0, offset1;  // the two padded levels each sample reads
  };
  Lobe lobe(const std::vector<LobeSample>& samples, double weight_sum) const {
    Lobe lobe;
    lobe.count = int(samples.size());
    lobe.weight_sum = weight_sum;
    const std::size_t padded_count = (samples.size() + kBatch - 1) / kBatch * kBatch;  // 0 if none
    for (std::size_t i = 0; i < padded_count; ++i) {
      const LobeSample s = i < samples.size() ? samples[i] : samples.back();
      const int lod1 = std::min(s.lod0 + 1, padded.levels() - 1);
      lobe.x.push_back(s.l.x);
      lobe.y.push_back(s.l.y);
      lobe.z.push_back(s.l.z);
      lobe.weight.push_back(s.weight);
      lobe.frac.push_back(s.frac);
      lobe.size0.push_back(padded.size(s.lod0));
      lobe.size1.push_back(padded.size(lod1));
      lobe.offset0.push_back(padded.offset(s.lod0));
      lobe.offset1.push_back(padded.offset(lod1));
    }
    return lobe;
  }

  // For samples start .. start + kBatch: the padded taps of both levels (index of the top-left
  // texel and texels per padded row), as LocalFrame::to_world, cube_face_uv and padded_tap
  // compute them (the face's switch as selects).
  static void locate_batch(const LocalFrame& frame, const Lobe& lobe, int start, int* index0, int* row0,
                           float* fx0, float* fy0, int* index1, int* row1, float* fx1, float* fy1) {
    const Vec3 t = frame.t, b = frame.b, n = frame.n;
    const float *lx = lobe.x.data() + start, *ly = lobe.y.data() + start, *lz = lobe.z.data() + start;
    const int *size0 = lobe.size0.data() + start, *size1 = lobe.size1.data() + start;
    const int *offset0 = lobe.offset0.data() + start, *offset1 = lobe.offset1.data() + start;
#if defined(__SSE2__)
    const __m128 tx = _mm_set1_ps(t.x), ty = _mm_set1_ps(t.y), tz = _mm_set1_ps(t.z);
    const __m128 bx = _mm_set1_ps(b.x), by = _mm_set1_ps(b.y), bz = _mm_set1_ps(b.z);
    const __m128 nx = _mm_set1_ps(n.x), ny = _mm_set1_ps(n.y), nz = _mm_set1_ps(n.z);
    const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128 half = _mm_set1_ps(0.5f);
    const auto select = [](__m128 mask, __m128 a, __m128 b) {
      return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
    };
    const auto mul32 = [](__m128i a, __m128i b) {  // SSE4.1's _mm_mullo_epi32 from SSE2
      const __m128i even = _mm_mul_epu32(a, b);
      const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a, 4), _mm_srli_si128(b, 4));
      return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
    };
    const auto floor_parts4 = [&](__m128 x, __m128i& i, __m128& f) {  // floor_parts, 4 at a time
      i = _mm_cvttps_epi32(x);
      f = _mm_cvtepi32_ps(i);
      const __m128 above = _mm_cmpgt_ps(f, x);
      i = _mm_add_epi32(i, _mm_castps_si128(above));  // above is -1 as an int
      f = _mm_sub_ps(f, _mm_and_ps(above, one));
    };
    const auto tap4 = [&](__m128i size, __m128i offset, __m128i face, __m128 s, __m128 u, int* index,
                          int* row, float* fx, float* fy) {
      const __m128 nf = _mm_cvtepi32_ps(size);
      const __m128 xf = _mm_sub_ps(_mm_mul_ps(s, nf), half), yf = _mm_sub_ps(_mm_mul_ps(u, nf), half);
      __m128i i, j;
      __m128 x0, y0;
      floor_parts4(xf, i, x0);
      floor_parts4(yf, j, y0);
      const __m128i one_i = _mm_set1_epi32(1), stride = _mm_add_epi32(size, _mm_set1_epi32(2));
      const __m128i face_row = _mm_add_epi32(_mm_add_epi32(mul32(face, stride), j), one_i);
      const __m128i at = _mm_add_epi32(_mm_add_epi32(mul32(face_row, stride), i), one_i);
      _mm_store_si128(reinterpret_cast<__m128i*>(index), _mm_add_epi32(offset, at));
      _mm_store_si128(reinterpret_cast<__m128i*>(row), stride);
      _mm_store_ps(fx, _mm_sub_ps(xf, x0));
      _mm_store_ps(fy, _mm_sub_ps(yf, y0));
    };
    for (int i = 0; i < kBatch; i += 4) {
      const __m128 x = _mm_loadu_ps(lx + i), y = _mm_loadu_ps(ly + i), z = _mm_loadu_ps(lz + i);
      const __m128 dx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, tx), _mm_mul_ps(y, bx)), _mm_mul_ps(z, nx));
      const __m128 dy = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, ty), _mm_mul_ps(y, by)), _mm_mul_ps(z, ny));
      const __m128 dz = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, tz), _mm_mul_ps(y, bz)), _mm_mul_ps(z, nz));
      const __m128 ax = _mm_andnot_ps(sign, dx), ay = _mm_andnot_ps(sign, dy), az = _mm_andnot_ps(sign, dz);
      const __m128 on_z = _mm_and_ps(_mm_cmpge_ps(az, ay), _mm_cmpge_ps(az, ax));
      const __m128 on_y = _mm_andnot_ps(on_z, _mm_cmpge_ps(ay, ax));
      const __m128 neg_x = _mm_cmplt_ps(dx, zero), neg_y = _mm_cmplt_ps(dy, zero);
      const __m128 neg_z = _mm_cmplt_ps(dz, zero);
      const __m128 sc = select(on_z, _mm_xor_ps(dx, _mm_and_ps(neg_z, sign)),
                               select(on_y, dx, _mm_xor_ps(dz, _mm_andnot_ps(neg_x, sign))));
      const __m128 tc = select(on_y, _mm_xor_ps(dz, _mm_and_ps(neg_y, sign)), _mm_xor_ps(dy, sign));
      const __m128 ma = select(on_z, az, select(on_y, ay, ax));
      // Masks are -1 as ints: +Z/-Z = 4 - neg_z, +Y/-Y = 2 - neg_y, +X/-X = -neg_x.
      const __m128i zf = _mm_sub_epi32(_mm_set1_epi32(kPosZ), _mm_castps_si128(neg_z));
      const __m128i yf = _mm_sub_epi32(_mm_set1_epi32(kPosY), _mm_castps_si128(neg_y));
      const __m128i xf = _mm_sub_epi32(_mm_set1_epi32(kPosX), _mm_castps_si128(neg_x));
      const __m128i mz = _mm_castps_si128(on_z), my = _mm_castps_si128(on_y);
      const __m128i face_xy = _mm_or_si128(_mm_and_si128(my, yf), _mm_andnot_si128(my, xf));
      const __m128i face = _mm_or_si128(_mm_and_si128(mz, zf), _mm_andnot_si128(mz, face_xy));
      const __m128 s = _mm_mul_ps(_mm_add_ps(_mm_div_ps(sc, ma), one), half);
      const __m128 u = _mm_mul_ps(_mm_add_ps(_mm_div_ps(tc, ma), one), half);
      const auto ints = [](const int* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
      tap4(ints(size0 + i), ints(offset0 + i), face, s, u, index0 + i, row0 + i, fx0 + i, fy0 + i);
      tap4(ints(size1 + i), ints(offset1 + i), face, s, u, index1 + i, row1 + i, fx1 + i, fy1 + i);
    }
#else
    for (int i = 0; i < kBatch; ++i) {
      const float dx = lx[i] * t.x + ly[i] * b.x + lz[i] * n.x;
      const float dy = lx[i] * t.y + ly[i] * b.y + lz[i] * n.y;
      const float dz = lx[i] * t.z + ly[i] * b.z + lz[i] * n.z;
      const float ax = std::abs(dx), ay = std::abs(dy), az = std::abs(dz);
      const bool on_z = az >= ay && az >= ax, on_y = !on_z && ay >= ax;
      const float sc = on_z ? (dz < 0.0f ? -dx : dx) : on_y ? dx : (dx < 0.0f ? dz : -dz);
      const float tc = on_y ? (dy < 0.0f ? -dz : dz) : -dy;
      const float ma = on_z ? az : on_y ? ay : ax;
      const int face = on_z ? (dz < 0.0f ? kNegZ : kPosZ) : on_y ? (dy < 0.0f ? kNegY : kPosY)
                                                                 : (dx < 0.0f ? kNegX : kPosX);
      const float s = (sc / ma + 1.0f) * 0.5f, u = (tc / ma + 1.0f) * 0.5f;
      const PaddedTap tap0 = padded_tap(size0[i], face, s, u), tap1 = padded_tap(size1[i], face, s, u);
      index0[i] = offset0[i] + tap0.index;
      index1[i] = offset1[i] + tap1.index;
      row0[i] = size0[i] + 2;
      row1[i] = size1[i] + 2;
      fx0[i] = tap0.fx;
      fy0[i] = tap0.fy;
      fx1[i] = tap1.fx;
      fy1[i] = tap1.fy;
    }
#endif
  }

  // filter_texel's sum, in batches: first every sample's direction, face, (s, t) and taps
  // (branch-free, vectorised), then the reads.
  void filter(const Lobe& lobe, const Vec3& n, float* out) const {
    const LocalFrame frame(n);
    const float* texels = padded.texels();
    Double4 acc;
    for (int start = 0; start < lobe.count; start += kBatch) {
      alignas(16) int index0[kBatch], index1[kBatch], row0[kBatch], row1[kBatch];
      alignas(16) float fx0[kBatch], fy0[kBatch], fx1[kBatch], fy1[kBatch];
      locate_batch(frame, lobe, start, index0, row0, fx0, fy0, index1, row1, fx1, fy1);
      const int m = std::min(kBatch, lobe.count - start);
      for (int i = 0; i < m; ++i) {
        Float4 a = bilerp(texels + std::size_t(index0[i]) * 4, std::size_t(row0[i]) * 4, fx0[i], fy0[i]);
        const float frac = lobe.frac[std::size_t(start + i)];
        if (frac > 0.0f) {
          const Float4 next =
              bilerp(texels + std::size_t(index1[i]) * 4, std::size_t(row1[i]) * 4, fx1[i], fy1[i]);
          a = a + Float4::splat(frac) * (next - a);
        }
        acc.add(double(lobe.weight[std::size_t(start + i)]), a);
      }
    }
    double sum[4];
    acc.store(sum);
    for (int c = 0; c < C; ++c) out[c] = float(sum[c] / lobe.weight_sum);
  }
};

template <int C>
struct LatLongSource {
  std::vector<FlatLevel> levels;
  explicit LatLongSource(const LatLongMap& map) {
    for (int l = 0; l < map.mip_levels(); ++l) {
      const Image& image = map.level(l);
      levels.push_back({image.data(), image.width(), image.height()});
    }
  }
  using Coord = Vec2;
  Coord locate(const Vec3& d) const { return latlong_uv_fast(d); }
  void read(int level, const Coord& uv, float* out) const {
    const FlatLevel& img = levels[std::size_t(level)];
    bilinear_flat<C, true>(img, uv.x * float(img.width), uv.y * float(img.height), out);
  }
  struct Lobe {
    std::vector<LobeSample> samples;
    double weight_sum = 0.0;
  };
  Lobe lobe(std::vector<LobeSample> samples, double weight_sum) const {
    return {std::move(samples), weight_sum};
  }
  void filter(const Lobe& lobe, const Vec3& n, float* out) const {
    filter_texel<C>(*this, lobe.samples, lobe.weight_sum, n, out);
  }
};

template <int C, typename Source>
void read_trilinear(const Source& source, float lod, const Vec3& d, float* out) {
  const int levels = int(source.levels.size());
  const auto coord = source.locate(d);
  trilinear<C>(lod, levels, [&](int l, float* o) { source.read(l, coord, o); }, out);
}

// What differs between layouts: the level sizes, the texel directions, and making a map.
struct CubeLayout {
  int size0;
  int width(int k) const { return std::max(1, size0 >> k); }
  std::size_t rows(int k) const { return 6 * std::size_t(width(k)); }
  std::size_t row_width(int k) const { return std::size_t(width(k)); }
  Vec3 direction(int k, std::size_t row, std::size_t i) const {
    const int n = width(k);
    const int face = int(row / std::size_t(n)), j = int(row % std::size_t(n));
    return cube_dir(face, Vec2((float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n)));
  }
  std::shared_ptr<EnvironmentMap> make(int k, int channels, FloatBuffer texels) const {
    return std::make_shared<CubeMap>(width(k), channels, std::move(texels));
  }
};

struct LatLongLayout {
  int width0, height0;
  int width(int k) const { return std::max(1, width0 >> k); }
  int height(int k) const { return std::max(1, height0 >> k); }
  std::size_t rows(int k) const { return std::size_t(height(k)); }
  std::size_t row_width(int k) const { return std::size_t(width(k)); }
  Vec3 direction(int k, std::size_t row, std::size_t i) const {
    return latlong_dir(Vec2((float(i) + 0.5f) / float(width(k)), (float(row) + 0.5f) / float(height(k))));
  }
  std::shared_ptr<EnvironmentMap> make(int k, int channels, FloatBuffer texels) const {
    Image image(width(k), height(k), channels);
    std::copy(texels.begin(), texels.end(), image.data());
    return std::make_shared<LatLongMap>(std::move(image));
  }
};

void check_options(const PrefilterOptions& o) {
  if (o.levels < 1 || o.levels > 16) throw InvalidArgument(concat("levels: expected 1..16, got ", o.levels));
  if (o.samples < 1 || o.samples > 65536) {
    throw InvalidArgument(concat("samples: expected 1..65536, got ", o.samples));
  }
  if (o.size && (*o.size < 1 || *o.size > 8192)) {
    throw InvalidArgument(concat("size: expected 1..8192 texels, got ", *o.size));
  }
}

// Fills every level. level0_copy: the source texels when level 0 keeps the source's size.
template <int C, typename Source, typename Layout>
std::vector<std::shared_ptr<const EnvironmentMap>> prefilter_levels(const EnvironmentMap& map, const Source& source,
                                                                    const Layout& layout, double texel_omega,
                                                                    double level0_lod, const float* level0_copy,
                                                                    const PrefilterOptions& o) {
  std::size_t total_rows = 0;
  for (int k = 0; k < o.levels; ++k) total_rows += layout.rows(k);
  if (o.progress) o.progress->start(total_rows);
  // Every level's rows in one parallel loop (the small levels alone would leave a core idle),
  // the largest first; each texel is a function of its direction alone.
  const int source_levels = int(source.levels.size());
  std::vector<typename Source::Lobe> lobes(std::size_t(o.levels));
  std::vector<FloatBuffer> texels(std::size_t(o.levels));  // every texel written below
  std::vector<std::size_t> first_row(std::size_t(o.levels) + 1, 0);  // of the loop, per level
  for (int k = 0; k < o.levels; ++k) {
    const std::size_t rows = layout.rows(k);
    texels[std::size_t(k)].resize(rows * layout.row_width(k) * C);
    const bool copy = k == 0 && level0_copy;
    if (copy) {
      std::copy(level0_copy, level0_copy + texels[0].size(), texels[0].begin());
      advance(o.progress, rows);
    } else if (k > 0) {
      double weight_sum = 0.0;
      std::vector<LobeSample> samples = lobe_samples(alpha_for_level(k, o.levels), o.samples, texel_omega,
                                                     source_levels, o.filtered, weight_sum);
      lobes[std::size_t(k)] = source.lobe(std::move(samples), weight_sum);
    }
    first_row[std::size_t(k) + 1] = first_row[std::size_t(k)] + (copy ? 0 : rows);
  }
  parallel_for(first_row.back(), 1, o.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q < end; ++q) {
      throw_if_cancelled(o.progress);
      const int k = int(std::upper_bound(first_row.begin(), first_row.end(), q) - first_row.begin()) - 1;
      const std::size_t r = q - first_row[std::size_t(k)], width = layout.row_width(k);
      float* row = texels[std::size_t(k)].data() + r * width * C;
      for (std::size_t i = 0; i < width; ++i) {
        const Vec3 n = layout.direction(k, r, i);
        if (k == 0) {
          read_trilinear<C>(source, float(level0_lod), n, row + i * C);
        } else {
          source.filter(lobes[std::size_t(k)], n, row + i * C);
        }
      }
      advance(o.progress, 1);
    }
  });
  std::vector<std::shared_ptr<const EnvironmentMap>> out;
  for (int k = 0; k < o.levels; ++k) {
    std::shared_ptr<EnvironmentMap> level = layout.make(k, map.channels(), std::move(texels[std::size_t(k)]));
    if (map.rotated() || map.scaled()) level = level->with_transform(map.to_world(), map.scale());
    out.push_back(std::move(level));
  }
  return out;
}

}  // namespace

PrefilteredMap prefilter_ggx(const EnvironmentMap& source, const PrefilterOptions& options) {
  check_options(options);
  source.build_mip_levels();
  std::vector<std::shared_ptr<const EnvironmentMap>> levels;
  if (const auto* cube = dynamic_cast<const CubeMap*>(&source)) {
    const int n = cube->size(), size = options.size.value_or(n);
    const double texel_omega = 4.0 * kPiD / (6.0 * double(n) * double(n));
    const double level0_lod = std::max(0.0, std::log2(double(n) / double(size)));
    const float* copy = size == n ? cube->data() : nullptr;
    with_channels(cube->channels(), [&](auto c) {
      constexpr int C = decltype(c)::value;
      levels = prefilter_levels<C>(source, CubeSource<C>(*cube), CubeLayout{size}, texel_omega, level0_lod, copy,
                                   options);
    });
  } else if (const LatLongMap* latlong = source.as_lat_long()) {
    const int w = latlong->width(), h = latlong->height();
    const int height = options.size.value_or(h);
    const int width = options.size ? std::max(1, int(std::lround(double(height) * double(w) / double(h)))) : w;
    const double texel_omega = 4.0 * kPiD / (double(w) * double(h));
    const double level0_lod = std::max(0.0, std::log2(double(h) / double(height)));
    const float* copy = height == h && width == w ? latlong->image().data() : nullptr;
    with_channels(latlong->channels(), [&](auto c) {
      constexpr int C = decltype(c)::value;
      levels = prefilter_levels<C>(source, LatLongSource<C>(*latlong), LatLongLayout{width, height}, texel_omega,
                                   level0_lod, copy, options);
    });
  } else {
    throw InvalidArgument(concat("prefilter_ggx: expected a cube or lat-long map, got a ", layout_name(source.layout()),
                                 " map (convert it with to_cube() first)"));
  }
  return PrefilteredMap(std::move(levels));
}

}  // namespace envmap

namespace envmap {

std::shared_ptr<const PrefilteredMap> prefiltered_environment(const std::shared_ptr<const EnvironmentMap>& map) {
  static ObjectCache<EnvironmentMap, PrefilteredMap> cache;
  return cache.get(map, [&] {
    PrefilterOptions options;
    options.levels = kRenderPrefilterLevels;
    options.samples = kRenderPrefilterSamples;
    const auto* cube = dynamic_cast<const CubeMap*>(map.get());
    const LatLongMap* latlong = map->as_lat_long();
    if ((cube && cube->size() <= kRenderPrefilterSize) || (latlong && latlong->height() <= kRenderPrefilterSize)) {
      return std::make_shared<const PrefilteredMap>(prefilter_ggx(*map, options));
    }
    return std::make_shared<const PrefilteredMap>(prefilter_ggx(*to_cube(*map, kRenderPrefilterSize), options));
  });
}

}  // namespace envmap
