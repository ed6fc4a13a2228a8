#include "envmap/environment/sampling.h"

#include <algorithm>
#include <cstddef>

#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

struct Tap {
  int index;
  float weight;
};

// Target texel k of `dst` covers source interval [k src/dst, (k+1) src/dst). Overlaps are computed
// in integers (units of 1/dst) so even sizes give exactly 0.5/0.5 and weights sum to 1.
std::vector<std::vector<Tap>> box_taps(int src, int dst) {
  std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(dst));
  for (int k = 0; k < dst; ++k) {
    const long long lo = (long long)k * src, hi = (long long)(k + 1) * src;
    for (int i = int(lo / dst); i < src && (long long)i * dst < hi; ++i) {
      const long long overlap = std::min(hi, (long long)(i + 1) * dst) - std::max(lo, (long long)i * dst);
      if (overlap > 0) taps[std::size_t(k)].push_back({i, float(double(overlap) / double(src))});
    }
  }
  return taps;
}

// One target row of the common case, C channels known at compile time so the loop vectorises.
template <int C>
void halve_row(const float* __restrict a, const float* __restrict b, float* __restrict out, std::size_t dst_w) {
  for (std::size_t x = 0; x < dst_w; ++x)
    for (std::size_t k = 0; k < std::size_t(C); ++k) {
      const std::size_t i = 2 * x * C + k;
      out[x * C + k] = 0.25f * ((a[i] + a[i + C]) + (b[i] + b[i + C]));
    }
}

// The common case, both sizes even: each target texel is the mean of 2 x 2 source texels.
// Rows are independent, so they run in parallel (deterministic: one writer per row).
void halve_raw(const float* src, int src_w, int channels, float* dst, int dst_w, int dst_h) {
  const std::size_t c = std::size_t(channels), in_row = std::size_t(src_w) * c,
                    out_row = std::size_t(dst_w) * c;
  with_channels(channels, [&](auto ch) {
    parallel_for(std::size_t(dst_h), std::max<std::size_t>(1, 65536 / out_row), 0,
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t y = begin; y < end; ++y) {
                     const float* a = src + 2 * y * in_row;
                     halve_row<decltype(ch)::value>(a, a + in_row, dst + y * out_row, std::size_t(dst_w));
                   }
                 });
  });
}

// Separable box filter: rows first (src_w -> dst_w), then columns (src_h -> dst_h).
void box_downsample_raw(const float* src, int src_w, int src_h, int channels, float* dst, int dst_w,
                        int dst_h) {
  if (src_w == 2 * dst_w && src_h == 2 * dst_h) {
    halve_raw(src, src_w, channels, dst, dst_w, dst_h);
    return;
  }
  const auto tx = box_taps(src_w, dst_w), ty = box_taps(src_h, dst_h);
  const std::size_t c = std::size_t(channels);
  std::vector<float> rows(std::size_t(src_h) * std::size_t(dst_w) * c, 0.0f);
  for (int j = 0; j < src_h; ++j) {
    const float* in = src + std::size_t(j) * std::size_t(src_w) * c;
    float* out = rows.data() + std::size_t(j) * std::size_t(dst_w) * c;
    for (int k = 0; k < dst_w; ++k)
      for (const Tap& tap : tx[std::size_t(k)])
        for (std::size_t ch = 0; ch < c; ++ch)
          out[std::size_t(k) * c + ch] += tap.weight * in[std::size_t(tap.index) * c + ch];
  }
  std::fill(dst, dst + std::size_t(dst_w) * std::size_t(dst_h) * c, 0.0f);
  const std::size_t row_len = std::size_t(dst_w) * c;
  for (int k = 0; k < dst_h; ++k) {
    float* out = dst + std::size_t(k) * row_len;
    for (const Tap& tap : ty[std::size_t(k)]) {
      const float* in = rows.data() + std::size_t(tap.index) * row_len;
      for (std::size_t x = 0; x < row_len; ++x) out[x] += tap.weight * in[x];
    }
  }
}

}  // namespace

int mip_level_count(int width, int height) {
  int levels = 1;
  for (int n = std::max(width, height); n > 1; n >>= 1) ++levels;
  return levels;
}

Image box_downsample(const Image& src, int width, int height) {
  if (width < 1 || height < 1 || width > src.width() || height > src.height()) {
    throw InvalidArgument(concat("box_downsample: target ", width, "x", height,
                                 " must be between 1x1 and the source ", src.width(), "x", src.height()));
  }
  Image dst = Image::for_overwrite(width, height, src.channels());  // box_downsample_raw sets every value
  box_downsample_raw(src.data(), src.width(), src.height(), src.channels(), dst.data(), width, height);
  return dst;
}

std::vector<Image> build_mip_chain(const Image& level0) {
  std::vector<Image> chain;
  const int levels = mip_level_count(level0.width(), level0.height());
  for (int l = 1; l < levels; ++l) {
    const Image& prev = l == 1 ? level0 : chain.back();
    chain.push_back(
        box_downsample(prev, std::max(1, level0.width() >> l), std::max(1, level0.height() >> l)));
  }
  return chain;
}

FlatPyramid::FlatPyramid(const Image& level0)
    : m_level0(level0), m_levels(mip_level_count(level0.width(), level0.height())) {
  m_view[0] = {level0.data(), level0.width(), level0.height()};
}

void FlatPyramid::build() const {
  std::call_once(m_once, [this] {
    m_mips = build_mip_chain(m_level0);
    for (std::size_t l = 1; l < std::size_t(m_levels); ++l) {
      const Image& img = m_mips[l - 1];
      m_view[l] = {img.data(), img.width(), img.height()};
    }
    m_built.store(true, std::memory_order_release);
  });
}

const Image& FlatPyramid::image(int l) const {
  if (l <= 0) return m_level0;
  build();
  return m_mips[std::size_t(std::min(l, m_levels - 1) - 1)];
}

std::vector<float> cube_downsample(const float* texels, int n, int channels) {
  const int m = std::max(1, n / 2);
  const std::size_t src_face = std::size_t(n) * std::size_t(n) * std::size_t(channels);
  const std::size_t dst_face = std::size_t(m) * std::size_t(m) * std::size_t(channels);
  std::vector<float> out(6 * dst_face);
  for (std::size_t f = 0; f < 6; ++f)
    box_downsample_raw(texels + f * src_face, n, n, channels, out.data() + f * dst_face, m, m);
  return out;
}

CubeLevel::CubeLevel(const float* texels, int n, int channels, std::vector<float> owned)
    : m_texels(texels), m_n(n), m_channels(channels), m_owned(std::move(owned)) {
  if (!m_owned.empty()) m_texels = m_owned.data();
  const std::size_t c = std::size_t(channels), un = std::size_t(n);
  m_edges.resize(6 * 4 * un * c);
  m_corners.resize(6 * 4 * c);
  // Edge texels: the neighbour's texel containing the direction of the extrapolated texel centre.
  // In double, the centre lands strictly inside the neighbour's texel (it moves < 0.5 texel
  // towards the neighbour's centre line), so floor() picks it without ties.
  for (int f = 0; f < 6; ++f) {
    for (int e = 0; e < 4; ++e) {
      for (int k = 0; k < n; ++k) {
        const int i = e == 0 ? -1 : (e == 1 ? n : k);
        const int j = e < 2 ? k : (e == 2 ? -1 : n);
        const DVec3 d = cube_point<double>(f, DVec2((i + 0.5) / n, (j + 0.5) / n));
        const CubeCoord<double> cc = cube_face_uv(d);
        const int ii = std::clamp(int(std::floor(cc.st.x * n)), 0, n - 1);
        const int jj = std::clamp(int(std::floor(cc.st.y * n)), 0, n - 1);
        const float* src = texel(cc.face, ii, jj);
        std::copy(src, src + c,
                  m_edges.data() + ((std::size_t(f) * 4 + std::size_t(e)) * un + std::size_t(k)) * c);
      }
    }
    // Corners: the mean of the three texels that meet at the cube corner.
    for (int corner = 0; corner < 4; ++corner) {
      const int i = (corner & 1) ? n : -1, j = (corner & 2) ? n : -1;
      const int ic = std::clamp(i, 0, n - 1), jc = std::clamp(j, 0, n - 1);
      const float* own = texel(f, ic, jc);
      const float* across_i = texel(f, i, jc);
      const float* across_j = texel(f, ic, j);
      float* out = m_corners.data() + (std::size_t(f) * 4 + std::size_t(corner)) * c;
      for (std::size_t ch = 0; ch < c; ++ch) out[ch] = (own[ch] + across_i[ch] + across_j[ch]) / 3.0f;
    }
  }
}

}  // namespace envmap
