#include "envmap/environment/importance.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "envmap/core/guided_search.h"
#include "envmap/core/object_cache.h"
#include "envmap/core/prefetch.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

float luminance(const Color& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// The index k with cdf[k] <= u < cdf[k + 1] among cdf[0 .. n], skipping empty intervals
// (std::upper_bound over cdf[1 .. n], through its guide: perf put a rough render's time in the
// cache misses of a plain binary search of a row).
int find_interval(const float* cdf, int n, const std::uint32_t* guide, float u) {
  const std::size_t k = guided_upper_bound(cdf + 1, std::size_t(n), guide, u);  // the first above u is cdf[k + 1]
  return std::clamp(int(k), 0, n - 1);
}

// A CDF of `weights` into cdf[0 .. n] (cdf[n] = 1); their sum (double) is returned.
double build_cdf(const double* weights, int n, float* cdf) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += weights[k];
  double running = 0.0;
  cdf[0] = 0.0f;
  for (int k = 0; k < n; ++k) {
    running += weights[k];
    cdf[k + 1] = sum > 0.0 ? float(running / sum) : float(k + 1) / float(n);
  }
  cdf[n] = 1.0f;
  return sum;
}

}  // namespace

EnvironmentSampler::EnvironmentSampler(const EnvironmentMap& map)
    : m_to_world(map.to_world()), m_map_from_world(map.map_from_world()) {
  const LatLongMap* lat_long = map.as_lat_long();
  Filter filter = Filter::Nearest;
  if (lat_long) {
    m_width = lat_long->width();
    m_height = lat_long->height();
  } else {
    m_height = std::clamp(int(std::lround(kPi / map.texel_angle())), 16, 1024);
    m_width = 2 * m_height;
    filter = Filter::Bilinear;
  }
  const int w = m_width, h = m_height;
  // Luminance at the cell centres (in map space: a world lookup of the rotated direction).
  std::vector<float> y(std::size_t(w) * h);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const Vec3 d = latlong_dir(Vec2((float(i) + 0.5f) / float(w), (float(j) + 0.5f) / float(h)));
      y[std::size_t(j) * w + i] = std::max(0.0f, luminance(map.sample(m_to_world * d, filter)));
    }
  }
  m_cos_edge.resize(std::size_t(h) + 1);
  for (int j = 0; j <= h; ++j) m_cos_edge[j] = float(std::cos(double(kPi) * j / h));
  m_cos_edge[0] = 1.0f;
  m_cos_edge[h] = -1.0f;

  std::vector<double> cell(w), row_weight(h);
  m_column_cdf.resize(std::size_t(h) * (w + 1));
  for (int j = 0; j < h; ++j) {
    const double omega = (double(m_cos_edge[j]) - double(m_cos_edge[j + 1])) * 2.0 * double(kPi) / w;
    for (int i = 0; i < w; ++i) {
      float m = 0.0f;  // the 3 x 3 neighbourhood's largest luminance (u wraps, v clamps)
      for (int dj = -1; dj <= 1; ++dj) {
        const int jj = std::clamp(j + dj, 0, h - 1);
        for (int di = -1; di <= 1; ++di) m = std::max(m, y[std::size_t(jj) * w + (i + di + w) % w]);
      }
      cell[i] = double(m) * omega;
    }
    row_weight[j] = build_cdf(cell.data(), w, column_cdf(j));
  }
  double total = 0.0;
  for (double r : row_weight) total += r;
  m_black = !(total > 0.0);
  if (m_black) {  // black: uniform over the sphere (every cell weighted by its solid angle)
    for (int j = 0; j < h; ++j) {
      row_weight[j] = double(m_cos_edge[j]) - double(m_cos_edge[j + 1]);
      for (int i = 0; i <= w; ++i) column_cdf(j)[i] = float(i) / float(w);
    }
  }
  m_row_cdf.resize(std::size_t(h) + 1);
  const double sum = build_cdf(row_weight.data(), h, m_row_cdf.data());
  m_row_probability.resize(h);
  for (int j = 0; j < h; ++j) m_row_probability[j] = float(row_weight[j] / sum);
  constexpr std::size_t kGuide = kGuideBuckets + 1;
  m_row_guide.resize(kGuide);
  build_guide(m_row_cdf.data() + 1, std::size_t(h), m_row_guide.data());
  m_column_guide.resize(std::size_t(h) * kGuide);
  for (int j = 0; j < h; ++j)
    build_guide(column_cdf(j) + 1, std::size_t(w), column_guide(j));
}

float EnvironmentSampler::cell_probability(int i, int j) const {
  const float* cdf = column_cdf(j);
  return m_row_probability[j] * (cdf[i + 1] - cdf[i]);
}

EnvironmentSampler::Sample EnvironmentSampler::sample(float u1, float u2) const {
  const int j = find_interval(m_row_cdf.data(), m_height, m_row_guide.data(), u1);
  const float* cdf = column_cdf(j);
  const int i = find_interval(cdf, m_width, column_guide(j), u2);
  // The remainders of u1, u2 within their intervals place the point in the cell.
  const float row_width = m_row_cdf[j + 1] - m_row_cdf[j], column_width = cdf[i + 1] - cdf[i];
  const float s = row_width > 0.0f ? std::clamp((u1 - m_row_cdf[j]) / row_width, 0.0f, 1.0f) : 0.5f;
  const float t = column_width > 0.0f ? std::clamp((u2 - cdf[i]) / column_width, 0.0f, 1.0f) : 0.5f;
  const float cos_theta = m_cos_edge[j] + s * (m_cos_edge[j + 1] - m_cos_edge[j]);
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  const float phi = 2.0f * kPi * (float(i) + t) / float(m_width);
  const Vec3 d(std::sin(phi) * sin_theta, cos_theta, -std::cos(phi) * sin_theta);
  Sample out;
  out.direction = m_to_world * d;
  const double omega = (double(m_cos_edge[j]) - double(m_cos_edge[j + 1])) * 2.0 * double(kPi) / m_width;
  out.pdf = float(double(m_row_probability[j]) * double(column_width) / omega);
  return out;
}

void EnvironmentSampler::sample_many(const float* u1, const float* u2, std::size_t count, Sample* out) const {
  constexpr std::size_t kChunk = 256;
  int row[kChunk];
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    const std::size_t n = std::min(kChunk, count - begin);
    // The rows (their CDF is small and stays cached), and a request for the column guide entry
    // each sample's search starts from; then, with the entries in, for the column CDF's line.
    for (std::size_t k = 0; k < n; ++k) {
      row[k] = find_interval(m_row_cdf.data(), m_height, m_row_guide.data(), u1[begin + k]);
      const int g = guide_bucket(u2[begin + k]);
      if (g >= 0) prefetch_address(column_guide(row[k]) + g);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const int g = guide_bucket(u2[begin + k]);
      if (g >= 0) prefetch_address(column_cdf(row[k]) + 1 + column_guide(row[k])[g]);
    }
    for (std::size_t k = 0; k < n; ++k) out[begin + k] = sample(u1[begin + k], u2[begin + k]);
  }
}

float EnvironmentSampler::pdf(const Vec3& direction) const {
  const Vec2 uv = latlong_uv(m_map_from_world * direction);
  const int i = std::clamp(int(uv.x * float(m_width)), 0, m_width - 1);
  const int j = std::clamp(int(uv.y * float(m_height)), 0, m_height - 1);
  const double omega = (double(m_cos_edge[j]) - double(m_cos_edge[j + 1])) * 2.0 * double(kPi) / m_width;
  return float(double(cell_probability(i, j)) / omega);
}

std::shared_ptr<const EnvironmentSampler> environment_sampler(const std::shared_ptr<const EnvironmentMap>& map) {
  static ObjectCache<EnvironmentMap, EnvironmentSampler> cache;
  return cache.get(map, [&] { return std::make_shared<const EnvironmentSampler>(*map); });
}

}  // namespace envmap
