#include "envmap/environment/sh_irradiance.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/core/float_buffer.h"
#include "envmap/core/object_cache.h"
#include "envmap/core/parallel.h"
#include "envmap/environment/flat_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/mapping.h"

namespace envmap {
namespace {

constexpr int kCount = 9;  // coefficients of order 2; lower orders take a prefix
using Sums = std::array<double, 3 * kCount>;  // [k * 3 + channel]

// The basis constants of the header's table.
const double kY0 = 0.5 / std::sqrt(kPiD);
const double kY1 = std::sqrt(3.0 / (4.0 * kPiD));
const double kY2 = std::sqrt(15.0 / (4.0 * kPiD));
const double kY20 = std::sqrt(5.0 / (16.0 * kPiD));
const double kY22 = std::sqrt(15.0 / (16.0 * kPiD));

void add_texel(Sums& sums, const DVec3& d, double solid_angle, const float* rgb) {
  double y[kCount];
  sh_basis(d, kMaxShOrder, y);
  for (int k = 0; k < kCount; ++k) {
    const double w = y[k] * solid_angle;
    for (int c = 0; c < 3; ++c) sums[std::size_t(k * 3 + c)] += w * double(rgb[c]);
  }
}

// The colour of a texel of `channels` floats: grey for 1 and 2 channels, alpha ignored.
void texel_rgb(const float* p, int channels, float* rgb) {
  if (channels >= 3) {
    rgb[0] = p[0], rgb[1] = p[1], rgb[2] = p[2];
  } else {
    rgb[0] = rgb[1] = rgb[2] = p[0];
  }
}

// Runs body(begin, end, sums) over fixed chunks of `count` rows and adds the chunks' sums in
// chunk order (the same order for any thread count).
template <typename Body>
Sums chunked_sum(std::size_t count, std::size_t grain, int threads, const Body& body) {
  std::vector<Sums> partial((count + grain - 1) / grain);
  for (Sums& s : partial) s.fill(0.0);
  parallel_for(count, grain, threads,
               [&](std::size_t begin, std::size_t end) { body(begin, end, partial[begin / grain]); });
  Sums total{};
  for (const Sums& s : partial)
    for (std::size_t k = 0; k < total.size(); ++k) total[k] += s[k];
  return total;
}

// Lat-long: the basis is separable in (theta, phi), so its integral over each texel is exact in
// closed form: per row, six integrals over [theta_0, theta_1] with weight sin(theta); per column,
// integrals of 1, sin, cos, sin cos, cos^2 over [phi_0, phi_1]. Per chunk of rows, the radiance
// times each row integral is summed per column (a vertical, vectorisable loop); then each
// column is combined with its phi integrals in double.
Sums project_lat_long(const LatLongMap& map, int threads) {
  const Image& image = map.image();
  const int w = image.width(), h = image.height(), channels = image.channels();
  const std::size_t n = std::size_t(w) * 3;
  struct Column {
    double one, sin, cos, sin_cos, cos_cos, sin_sin;
  };
  std::vector<Column> columns(static_cast<std::size_t>(w));
  for (int i = 0; i < w; ++i) {
    const double p0 = 2.0 * kPiD * double(i) / double(w), p1 = 2.0 * kPiD * double(i + 1) / double(w);
    Column& col = columns[std::size_t(i)];
    col.one = p1 - p0;
    col.sin = std::cos(p0) - std::cos(p1);
    col.cos = std::sin(p1) - std::sin(p0);
    col.sin_cos = 0.5 * (std::sin(p1) * std::sin(p1) - std::sin(p0) * std::sin(p0));
    col.cos_cos = 0.5 * (p1 - p0) + 0.25 * (std::sin(2.0 * p1) - std::sin(2.0 * p0));
    col.sin_sin = col.one - col.cos_cos;
  }
  return chunked_sum(std::size_t(h), 32, threads, [&](std::size_t begin, std::size_t end, Sums& sums) {
    std::vector<float> acc(6 * n, 0.0f), rgb_row(channels == 3 ? 0 : 4 * n);
    float* __restrict a0 = acc.data();
    float* __restrict a1 = a0 + n;
    float* __restrict a2 = a1 + n;
    float* __restrict a3 = a2 + n;
    float* __restrict a4 = a3 + n;
    float* __restrict a5 = a4 + n;
    // Rows in groups of four, so each accumulator is loaded and stored once per four rows.
    constexpr std::size_t kGroup = 4;
    std::vector<float> zeros(n, 0.0f);
    for (std::size_t g = begin; g < end; g += kGroup) {
      float wt[kGroup][6];
      const float* rows[kGroup];
      for (std::size_t r = 0; r < kGroup; ++r) {
        const std::size_t j = g + r;
        if (j >= end) {  // past the chunk: a zero row of zero weight
          for (float& x : wt[r]) x = 0.0f;
          rows[r] = zeros.data();
          continue;
        }
        const double t0 = kPiD * double(j) / double(h), t1 = kPiD * double(j + 1) / double(h);
        const double c0 = std::cos(t0), c1 = std::cos(t1), s0 = std::sin(t0), s1 = std::sin(t1);
        // Integrals over the row of sin(theta) times 1, cos, sin, sin cos, sin^2, cos^2.
        wt[r][0] = float(c0 - c1);
        wt[r][1] = float(0.5 * (s1 * s1 - s0 * s0));
        wt[r][2] = float(0.5 * (t1 - t0) - 0.25 * (std::sin(2.0 * t1) - std::sin(2.0 * t0)));
        wt[r][3] = float((s1 * s1 * s1 - s0 * s0 * s0) / 3.0);
        wt[r][4] = float((c0 - c1) - (c0 * c0 * c0 - c1 * c1 * c1) / 3.0);
        wt[r][5] = float((c0 * c0 * c0 - c1 * c1 * c1) / 3.0);
        const float* src = image.data() + j * std::size_t(w) * std::size_t(channels);
        rows[r] = src;
        if (channels != 3) {
          float* grey = rgb_row.data() + r * n;
          for (std::size_t i = 0; i < std::size_t(w); ++i)
            texel_rgb(src + i * std::size_t(channels), channels, grey + i * 3);
          rows[r] = grey;
        }
      }
      const float* __restrict r0 = rows[0];
      const float* __restrict r1 = rows[1];
      const float* __restrict r2 = rows[2];
      const float* __restrict r3 = rows[3];
      float* __restrict out[6] = {a0, a1, a2, a3, a4, a5};
      for (std::size_t k = 0; k < 6; ++k) {
        float* __restrict a = out[k];
        const float w0 = wt[0][k], w1 = wt[1][k], w2 = wt[2][k], w3 = wt[3][k];
        for (std::size_t x = 0; x < n; ++x) a[x] += (w0 * r0[x] + w1 * r1[x]) + (w2 * r2[x] + w3 * r3[x]);
      }
    }
    // x = sin(theta) sin(phi), y = cos(theta), z = -sin(theta) cos(phi) (mapping.h's latlong_dir).
    for (std::size_t i = 0; i < std::size_t(w); ++i) {
      const Column& col = columns[i];
      for (std::size_t ch = 0; ch < 3; ++ch) {
        const std::size_t x = i * 3 + ch;
        const double A = a0[x], B = a1[x], C = a2[x], D = a3[x], E = a4[x], F = a5[x];
        sums[0 * 3 + ch] += kY0 * A * col.one;
        sums[1 * 3 + ch] += kY1 * B * col.one;
        sums[2 * 3 + ch] -= kY1 * C * col.cos;
        sums[3 * 3 + ch] += kY1 * C * col.sin;
        sums[4 * 3 + ch] += kY2 * D * col.sin;
        sums[5 * 3 + ch] -= kY2 * D * col.cos;
        sums[6 * 3 + ch] += kY20 * (3.0 * E * col.cos_cos - A * col.one);
        sums[7 * 3 + ch] -= kY2 * E * col.sin_cos;
        sums[8 * 3 + ch] += kY22 * (E * col.sin_sin - F * col.one);
      }
    }
  });
}

// The solid angle of the face region [0, x] x [0, y] of the unit cube's face plane at distance 1
// (signed), whose double differences give a texel's exact solid angle.
double face_area(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

// Every texel of a cube of `size` per face, in face-row order: visit(face, i, j, dir, omega).
template <typename Visit>
Sums over_cube_texels(int size, int threads, const Visit& visit) {
  const std::size_t rows = 6 * std::size_t(size);
  const double step = 2.0 / double(size);
  return chunked_sum(rows, 16, threads, [&](std::size_t begin, std::size_t end, Sums& sums) {
    std::vector<double> lower(std::size_t(size) + 1), upper(std::size_t(size) + 1);
    for (std::size_t r = begin; r < end; ++r) {
      const int face = int(r / std::size_t(size)), j = int(r % std::size_t(size));
      const double y0 = -1.0 + step * double(j), y1 = -1.0 + step * double(j + 1);
      for (int i = 0; i <= size; ++i) {
        const double x = -1.0 + step * double(i);
        lower[std::size_t(i)] = face_area(x, y0);
        upper[std::size_t(i)] = face_area(x, y1);
      }
      for (int i = 0; i < size; ++i) {
        const std::size_t a = std::size_t(i), b = a + 1;
        const double omega = upper[b] - upper[a] - lower[b] + lower[a];
        const DVec2 st{(double(i) + 0.5) / double(size), (double(j) + 0.5) / double(size)};
        visit(sums, face, i, j, cube_dir(face, st), omega);
      }
    }
  });
}

Sums project_cube(const CubeMap& map, int threads) {
  const int n = map.size(), channels = map.channels();
  const float* data = map.data();
  return over_cube_texels(n, threads, [&](Sums& sums, int face, int i, int j, const DVec3& d, double omega) {
    const std::size_t un = std::size_t(n);
    const std::size_t index = (std::size_t(face) * un + std::size_t(j)) * un + std::size_t(i);
    float rgb[3];
    texel_rgb(data + index * std::size_t(channels), channels, rgb);
    add_texel(sums, d, omega, rgb);
  });
}

// Flat maps: a cube quadrature reading the nearest texel of each quadrature direction (as a
// Nearest lookup does), so rims, clamping and mirroring count as the map shows them.
Sums project_flat(const FlatMap& map, int threads) {
  const Image& image = map.image();
  const int w = image.width(), h = image.height(), channels = image.channels();
  const FlatProjection& projection = map.projection();
  return over_cube_texels(h, threads, [&](Sums& sums, int, int, int, const DVec3& d, double omega) {
    const Vec2 xy = projection.image_xy(Vec3(d));
    const int i = std::clamp(int(std::floor(xy.x * float(w))), 0, w - 1);
    const int j = std::clamp(int(std::floor(xy.y * float(h))), 0, h - 1);
    float rgb[3];
    const std::size_t index = std::size_t(j) * std::size_t(w) + std::size_t(i);
    texel_rgb(image.data() + index * std::size_t(channels), channels, rgb);
    add_texel(sums, d, omega, rgb);
  });
}

int band_of(int k) { return k == 0 ? 0 : (k < 4 ? 1 : 2); }

}  // namespace

int sh_coefficient_count(int order) {
  if (order < 0 || order > kMaxShOrder) {
    throw InvalidArgument(concat("order: expected 0, 1 or 2 (bands 0..order), got ", order));
  }
  return (order + 1) * (order + 1);
}

int sh_order_of_count(std::size_t count) {
  for (int order = 0; order <= kMaxShOrder; ++order) {
    if (std::size_t((order + 1) * (order + 1)) == count) return order;
  }
  throw InvalidArgument(concat("coeffs: expected 1, 4 or 9 SH coefficients (orders 0, 1, 2), got ", count));
}

void sh_basis(const DVec3& d, int order, double* y) {
  y[0] = kY0;
  if (order < 1) return;
  y[1] = kY1 * d.y;
  y[2] = kY1 * d.z;
  y[3] = kY1 * d.x;
  if (order < 2) return;
  y[4] = kY2 * d.x * d.y;
  y[5] = kY2 * d.y * d.z;
  y[6] = kY20 * (3.0 * d.z * d.z - 1.0);
  y[7] = kY2 * d.x * d.z;
  y[8] = kY22 * (d.x * d.x - d.y * d.y);
}

double sh_cosine_lobe(int l) {
  switch (l) {
    case 0:
      return kPiD;
    case 1:
      return 2.0 * kPiD / 3.0;
    case 2:
      return kPiD / 4.0;
    default:
      throw InvalidArgument(concat("SH band ", l, " is beyond the supported order ", kMaxShOrder));
  }
}

double sh_window_weight(ShWindow window, int l, int order) {
  const double x = double(l) / double(order + 1);
  switch (window) {
    case ShWindow::Hanning:
      return 0.5 * (1.0 + std::cos(kPiD * x));
    case ShWindow::Lanczos:
      return l == 0 ? 1.0 : std::sin(kPiD * x) / (kPiD * x);
    default:
      return 1.0;
  }
}

ShCoeffs sh_project(const EnvironmentMap& map, int order, int threads) {
  const int count = sh_coefficient_count(order);
  Sums sums{};
  if (const LatLongMap* lat_long = map.as_lat_long()) {
    sums = project_lat_long(*lat_long, threads);
  } else if (const auto* cube = dynamic_cast<const CubeMap*>(&map)) {
    sums = project_cube(*cube, threads);
  } else if (const auto* flat = dynamic_cast<const FlatMap*>(&map)) {
    sums = project_flat(*flat, threads);
  } else {
    throw InvalidArgument(concat("sh_irradiance: unsupported map layout ", layout_name(map.layout())));
  }
  ShCoeffs coeffs(static_cast<std::size_t>(kCount));
  for (std::size_t k = 0; k < coeffs.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) coeffs[k][c] = sums[k * 3 + c] * double(map.scale());
  if (map.rotated()) coeffs = sh_rotate(coeffs, glm::dmat3(map.to_world()));
  coeffs.resize(std::size_t(count));
  return coeffs;
}

std::shared_ptr<const ShCoeffs> sh_projection(const std::shared_ptr<const EnvironmentMap>& map) {
  static ObjectCache<EnvironmentMap, ShCoeffs> cache;
  return cache.get(map, [&] { return std::make_shared<const ShCoeffs>(sh_project(*map, kMaxShOrder)); });
}

ShCoeffs sh_rotate(const ShCoeffs& coeffs, const glm::dmat3& world_from_map) {
  const int order = sh_order_of_count(coeffs.size());
  const std::size_t count = coeffs.size();
  // result_j = sum_j' [integral Y_j(d) Y_j'(R^T d) dd] coeffs_j'; the integrand is a polynomial of
  // degree <= 4 on the sphere, which 3-point Gauss-Legendre in z times 6 equal steps in phi
  // integrates exactly.
  const double gz[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const glm::dmat3 map_from_world = glm::transpose(world_from_map);
  ShCoeffs out(count, {0.0, 0.0, 0.0});
  for (int a = 0; a < 3; ++a) {
    for (int p = 0; p < 6; ++p) {
      const double z = gz[a], r = std::sqrt(1.0 - z * z), phi = 2.0 * kPiD * (double(p) + 0.5) / 6.0;
      const DVec3 d{r * std::cos(phi), r * std::sin(phi), z};
      const double weight = gw[a] * 2.0 * kPiD / 6.0;
      double yw[kCount], ym[kCount];
      sh_basis(d, order, yw);
      sh_basis(map_from_world * d, order, ym);
      std::array<double, 3> value{0.0, 0.0, 0.0};
      for (std::size_t k = 0; k < count; ++k)
        for (std::size_t c = 0; c < 3; ++c) value[c] += ym[k] * coeffs[k][c];
      for (std::size_t k = 0; k < count; ++k)
        for (std::size_t c = 0; c < 3; ++c) out[k][c] += weight * yw[k] * value[c];
    }
  }
  return out;
}

std::array<double, 3> sh_irradiance_at(const ShCoeffs& coeffs, const DVec3& n, ShWindow window) {
  const int order = sh_order_of_count(coeffs.size());
  double y[kCount];
  sh_basis(n, order, y);
  std::array<double, 3> e{0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < coeffs.size(); ++k) {
    const int l = band_of(int(k));
    const double f = sh_cosine_lobe(l) * sh_window_weight(window, l, order) * y[k];
    for (std::size_t c = 0; c < 3; ++c) e[c] += f * coeffs[k][c];
  }
  return e;
}

std::shared_ptr<CubeMap> sh_irradiance_cube(const ShCoeffs& coeffs, int size, ShWindow window, int threads) {
  sh_order_of_count(coeffs.size());
  if (size < 1) throw InvalidArgument(concat("size: expected a cube face size >= 1, got ", size));
  const std::size_t n = std::size_t(size);
  FloatBuffer faces(6 * n * n * 3);  // every texel written below
  parallel_for(6 * n, 16, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const int face = int(r / n);
      const double t = (double(r % n) + 0.5) / double(size);
      for (std::size_t i = 0; i < n; ++i) {
        const DVec3 d = cube_dir(face, DVec2{(double(i) + 0.5) / double(size), t});
        const std::array<double, 3> e = sh_irradiance_at(coeffs, d, window);
        for (std::size_t c = 0; c < 3; ++c) faces[(r * n + i) * 3 + c] = float(e[c]);
      }
    }
  });
  return std::make_shared<CubeMap>(size, 3, std::move(faces));
}

}  // namespace envmap
