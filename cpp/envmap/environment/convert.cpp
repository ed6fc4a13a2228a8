#include "envmap/environment/convert.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/float_buffer.h"
#include "envmap/core/memory_budget.h"
#include "envmap/core/parallel.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/finite.h"

namespace envmap {
namespace {

// Output layouts: the direction at continuous pixel coordinates (x, y) of image `index`
// (a cube face; 0 otherwise), and extent(i, j): the angular size of texel (i, j) along its
// rows and its columns.
// centre(index, i, j) is dir(index, i + 0.5, j + 0.5), from tables where that saves trigonometry;
// centres(index, j, i0, count, x, y, z) writes centre(index, i0 + k, j), k < count, the same bits,
// in loops the compiler vectorises where the layout allows (lat-long, cube).
struct LatLongOut {
  int w, h;
  std::vector<float> sin_phi, cos_phi, sin_theta, cos_theta;  // at texel centres
  LatLongOut(int width, int height) : w(width), h(height) {
    for (int i = 0; i < w; ++i) {
      const double phi = 2.0 * kPiD * (i + 0.5) / w;
      sin_phi.push_back(float(std::sin(phi)));
      cos_phi.push_back(float(std::cos(phi)));
    }
    for (int j = 0; j < h; ++j) {
      const double theta = kPiD * (j + 0.5) / h;
      sin_theta.push_back(float(std::sin(theta)));
      cos_theta.push_back(float(std::cos(theta)));
    }
  }
  Vec3 dir(int, float x, float y) const { return latlong_dir(Vec2(x / float(w), y / float(h))); }
  Vec3 centre(int, int i, int j) const {
    const std::size_t a = std::size_t(i), b = std::size_t(j);
    return {sin_phi[a] * sin_theta[b], cos_theta[b], -cos_phi[a] * sin_theta[b]};
  }
  void centres(int, int j, int i0, int count, float* x, float* y, float* z) const {
    const float st = sin_theta[std::size_t(j)], ct = cos_theta[std::size_t(j)];
    const float* sp = sin_phi.data() + i0;
    const float* cp = cos_phi.data() + i0;
    for (int k = 0; k < count; ++k) x[k] = sp[k] * st, y[k] = ct, z[k] = -cp[k] * st;
  }
  Vec2 extent(int, int j) const {
    return {2.0f * kPi / float(w) * sin_theta[std::size_t(j)], kPi / float(h)};
  }
};

// centre() lane by lane for layouts without a faster form.
template <typename Out>
void centres_one_by_one(const Out& out, int index, int j, int i0, int count, float* x, float* y, float* z) {
  for (int k = 0; k < count; ++k) {
    const Vec3 d = out.centre(index, i0 + k, j);
    x[k] = d.x, y[k] = d.y, z[k] = d.z;
  }
}

struct CubeOut {
  int n;
  Vec3 dir(int face, float x, float y) const { return cube_point(face, Vec2(x / float(n), y / float(n))); }
  Vec3 centre(int face, int i, int j) const { return dir(face, float(i) + 0.5f, float(j) + 0.5f); }
  // cube_point()'s arithmetic with its switch on the face taken once for the stretch
  // (count <= kLookupBatch, a stretch).
  void centres(int face, int j, int i0, int count, float* x, float* y, float* z) const {
    const float fn = float(n);
    const float tc = 2.0f * ((float(j) + 0.5f) / fn) - 1.0f;
    float sc[kLookupBatch];
    for (int k = 0; k < count; ++k) sc[k] = 2.0f * ((float(i0 + k) + 0.5f) / fn) - 1.0f;
    auto fill = [count](float* out, const float* from, float sign) {
      for (int k = 0; k < count; ++k) out[k] = sign * from[k];
    };
    auto constant = [count](float* out, float value) { std::fill(out, out + count, value); };
    switch (face) {
      case kPosX: constant(x, 1.0f), constant(y, -tc), fill(z, sc, -1.0f); break;
      case kNegX: constant(x, -1.0f), constant(y, -tc), fill(z, sc, 1.0f); break;
      case kPosY: fill(x, sc, 1.0f), constant(y, 1.0f), constant(z, tc); break;
      case kNegY: fill(x, sc, 1.0f), constant(y, -1.0f), constant(z, -tc); break;
      case kPosZ: fill(x, sc, 1.0f), constant(y, -tc), constant(z, 1.0f); break;
      default: fill(x, sc, -1.0f), constant(y, -tc), constant(z, -1.0f); break;
    }
  }
  Vec2 extent(int i, int j) const {
    return Vec2(cube_texel_angle(n, 2.0f * (float(i) + 0.5f) / float(n) - 1.0f,
                                 2.0f * (float(j) + 0.5f) / float(n) - 1.0f));
  }
};

struct SphereOut {
  int n;
  Mat3 world_from_eye;
  Vec3 dir(int, float x, float y) const {
    return world_from_eye * spheremap_dir(Vec2(x / float(n), 1.0f - y / float(n)));
  }
  Vec3 centre(int index, int i, int j) const { return dir(index, float(i) + 0.5f, float(j) + 0.5f); }
  void centres(int index, int j, int i0, int count, float* x, float* y, float* z) const {
    centres_one_by_one(*this, index, j, i0, count, x, y, z);
  }
  Vec2 extent(int, int) const { return Vec2(4.0f / float(n)); }
};

// Angular, fisheye and dual fisheye (FlatProjection's inverse), `w` x `n` texels.
struct FlatOut {
  int w, n;
  FlatProjection projection;
  Vec3 dir(int, float x, float y) const { return projection.dir(Vec2(x / float(w), y / float(n))); }
  Vec3 centre(int index, int i, int j) const { return dir(index, float(i) + 0.5f, float(j) + 0.5f); }
  void centres(int index, int j, int i0, int count, float* x, float* y, float* z) const {
    centres_one_by_one(*this, index, j, i0, count, x, y, z);
  }
  Vec2 extent(int, int) const { return Vec2(projection.texel_angle(n)); }
};

// True if a trilinear read of Src at a cone takes the same mip level in every direction
// (lat-long: one texel angle); then that level is worked out once per output texel, for all
// six cube faces, rather than once per read (a log2 each).
template <typename Src>
constexpr bool kLodIndependentOfDirection = std::is_same<Src, LatLongMap>::value;

// Fills `rows` rows of `width` texels (image `index` = row / rows_per_image) into dst, and
// returns whether every value written is finite (each row checked as it is finished, in cache).
// Src is a concrete (final) map type, so its calls are direct, not virtual.
template <typename Src, typename Out>
bool convert(const Src& src, const Out& out, int width, int rows_per_image, int images, float* dst,
             Progress* progress, int threads) {
  const int channels = src.channels();
  const std::size_t rows = std::size_t(rows_per_image) * std::size_t(images);
  if (progress) progress->start(rows);
  // A task takes row j of every image: a texel's footprint (extent(i, j), hence its
  // supersampling and cone) is the same in every image, so it is worked out once for all six
  // cube faces.
  const std::size_t per_row = std::size_t(width) * std::size_t(images);
  const std::size_t grain = std::max<std::size_t>(1, 16384 / per_row);
  // Build the pyramid first: built inside the loop, one thread would build it while the
  // others wait on it instead of helping.
  src.build_mip_levels();
  const float coarsest = src.texel_angle();  // read once, not per texel through the map's texels
  const int source_levels = src.mip_levels();
  // Reads go through the map's batched lookup (EnvironmentMap::sample_batch, the same bits as
  // one read at a time), so a whole texel's sub-samples must fit in one batch.
  static_assert(kLookupBatch >= 64, "a texel of 8 x 8 sub-samples must fit in one batch");
  const LevelBy level_by = kLodIndependentOfDirection<Src> ? LevelBy::Lod : LevelBy::Cone;
  std::atomic<bool> finite{true};
  // Row jr of image `index` in dst.
  const std::size_t row_floats = std::size_t(width) * std::size_t(channels);
  auto row_of = [&](int index, std::size_t jr) {
    return dst + (std::size_t(index) * std::size_t(rows_per_image) + jr) * row_floats;
  };
  parallel_for(std::size_t(rows_per_image), grain, threads, [&](std::size_t begin, std::size_t end) {
    throw_if_cancelled(progress);
    // Per texel of a stretch of the row: sub-samples per axis and the cone each read stands for.
    int kxs[kLookupBatch], kys[kLookupBatch];
    float cones[kLookupBatch], lods[kLookupBatch];
    // The queued reads: directions, their levels (lod or cone), and the colours read.
    float bx[kLookupBatch], by[kLookupBatch], bz[kLookupBatch], batch_levels[kLookupBatch];
    float colours[kLookupBatch * kMaxMapChannels];
    for (std::size_t jr = begin; jr < end; ++jr) {
      const int j = int(jr);
      const float y = float(j);
      for (int i0 = 0; i0 < width; i0 += int(kLookupBatch)) {
        const int i1 = std::min(width, i0 + int(kLookupBatch));
        const int count = i1 - i0;
        // In loops the compiler vectorises (all but the lods' log2): each texel's extent, then its
        // sub-samples (supersampling_for(), written with selects for this) and cone.
        float ex[kLookupBatch], ey[kLookupBatch];
        for (int k = 0; k < count; ++k) {
          const Vec2 extent = out.extent(i0 + k, j);
          ex[k] = extent.x, ey[k] = extent.y;
        }
        int several = 0;  // any texel of more than one read
        for (int k = 0; k < count; ++k) {
          const int kx = supersampling_for(ex[k] / coarsest), ky = supersampling_for(ey[k] / coarsest);
          kxs[k] = kx, kys[k] = ky;
          several |= int(kx * ky != 1);
          cones[k] = std::sqrt(ex[k] * ey[k] / float(kx * ky));
        }
        const bool one_read_each = several == 0;  // every texel of the stretch one read at its centre
        if (kLodIndependentOfDirection<Src>)
          for (int k = 0; k < count; ++k) lods[k] = lod_from_cone(cones[k], coarsest, source_levels);
        for (int index = 0; index < images; ++index) {
          float* row = row_of(index, jr);
          if (one_read_each) {  // the queue below, all of it at once: the centres straight into the row
            out.centres(index, j, i0, i1 - i0, bx, by, bz);
            src.sample_batch(DirectionArrays{bx, by, bz}, std::size_t(i1 - i0), Filter::Trilinear, level_by,
                             kLodIndependentOfDirection<Src> ? lods : cones,
                             row + std::size_t(i0) * std::size_t(channels));
            continue;
          }
          // Texels [queued_from, i) have their m reads queued; flush() reads them and writes each
          // texel: its one read, or the mean of its kx x ky (summed in queue order, then scaled).
          std::size_t m = 0;
          int queued_from = i0;
          auto flush = [&](int upto) {
            if (m == 0) return;
            const bool dense = m == std::size_t(upto - queued_from);  // one read a texel: straight into the row
            float* target = dense ? row + std::size_t(queued_from) * std::size_t(channels) : colours;
            src.sample_batch(DirectionArrays{bx, by, bz}, m, Filter::Trilinear, level_by, batch_levels, target);
            if (!dense) {
              const float* read = colours;
              for (int i = queued_from; i < upto; ++i) {
                const int reads = kxs[i - i0] * kys[i - i0];
                float* px = row + std::size_t(i) * std::size_t(channels);
                if (reads == 1) {
                  std::copy(read, read + channels, px);
                } else {
                  float sum[kMaxMapChannels] = {};
                  for (int q = 0; q < reads; ++q)
                    for (int c = 0; c < channels; ++c) sum[c] += read[std::size_t(q * channels + c)];
                  const float area = (1.0f / float(kxs[i - i0])) * (1.0f / float(kys[i - i0]));
                  for (int c = 0; c < channels; ++c) px[c] = sum[c] * area;
                }
                read += std::size_t(reads) * std::size_t(channels);
              }
            }
            m = 0;
            queued_from = upto;
          };
          for (int i = i0; i < i1; ++i) {
            const int kx = kxs[i - i0], ky = kys[i - i0];
            if (m + std::size_t(kx * ky) > kLookupBatch) flush(i);
            const float level = kLodIndependentOfDirection<Src> ? lods[i - i0] : cones[i - i0];
            auto queue = [&](const Vec3& d) {
              bx[m] = d.x, by[m] = d.y, bz[m] = d.z, batch_levels[m] = level;
              ++m;
            };
            if (kx == 1 && ky == 1) {
              queue(out.centre(index, i, j));
              continue;
            }
            const float x = float(i), step_x = 1.0f / float(kx), step_y = 1.0f / float(ky);
            for (int b = 0; b < ky; ++b)
              for (int a = 0; a < kx; ++a)
                queue(out.dir(index, x + (float(a) + 0.5f) * step_x, y + (float(b) + 0.5f) * step_y));
          }
          flush(i1);
        }
      }
      for (int index = 0; index < images; ++index)
        if (!all_finite(row_of(index, jr), row_floats)) finite.store(false, std::memory_order_relaxed);
    }
    advance(progress, (end - begin) * std::size_t(images));
  });
  return finite.load();
}

// convert() for the concrete type of src; returns how the output map is to check its values.
template <typename Out>
FiniteCheck convert_any(const EnvironmentMap& src, const Out& out, int width, int rows_per_image, int images,
                        float* dst, Progress* progress, int threads) {
  bool finite = false;
  if (const auto* p = dynamic_cast<const LatLongMap*>(&src)) {
    finite = convert(*p, out, width, rows_per_image, images, dst, progress, threads);
  } else if (const auto* q = dynamic_cast<const CubeMap*>(&src)) {
    finite = convert(*q, out, width, rows_per_image, images, dst, progress, threads);
  } else if (const auto* s = dynamic_cast<const FlatMap*>(&src)) {
    finite = convert(*s, out, width, rows_per_image, images, dst, progress, threads);
  } else {
    finite = convert(src, out, width, rows_per_image, images, dst, progress, threads);
  }
  // Not finite (filtering overflowed): the map's own check then names the first bad value.
  return finite ? FiniteCheck::AlreadyChecked : FiniteCheck::Check;
}

void check_size(const char* what, int size, int minimum) {
  if (size < minimum || size > kMaxConvertSize) {
    throw InvalidArgument(
        concat(what, " must be between ", minimum, " and ", kMaxConvertSize, ", got ", size));
  }
}

}  // namespace

// Selects rather than branches, and the ceil as a truncation plus one where that fell short
// (SSE2 has no vector ceil), so that convert()'s loop over a stretch vectorises. Every ratio
// takes the ceil, clamped to 16 first (NaN to 16) to keep the conversion to int in range.
int supersampling_for(float ratio) {
  const float half = std::min(16.0f, ratio) * 0.5f;
  const int whole = int(half);
  const int halves = whole + int(float(whole) < half);
  return ratio > 2.0f ? (ratio >= 16.0f ? 8 : halves) : 1;
}

std::shared_ptr<LatLongMap> to_latlong(const EnvironmentMap& source, int width, Progress* progress,
                                       int threads) {
  check_size("lat-long width", width, 2);
  if (width % 2 != 0)
    throw InvalidArgument(concat("lat-long width must be even (height = width / 2), got ", width));
  Image image = Image::for_overwrite(width, width / 2, source.channels());  // every texel is converted
  const FiniteCheck check =
      convert_any(source, LatLongOut{width, width / 2}, width, width / 2, 1, image.data(), progress, threads);
  return std::make_shared<LatLongMap>(std::move(image), check);
}

std::shared_ptr<CubeMap> to_cube(const EnvironmentMap& source, int size, Progress* progress, int threads) {
  check_size("cube face size", size, 1);
  check_allocation(6.0 * size * size * source.channels() * sizeof(float),
                   concat("a cube map of 6 x ", size, "x", size, "x", source.channels(), " floats"));
  // Every texel is written by the conversion, whose threads also fault the pages in.
  FloatBuffer faces(6 * std::size_t(size) * std::size_t(size) * std::size_t(source.channels()));
  const FiniteCheck check =
      convert_any(source, CubeOut{size}, size, size, 6, faces.data(), progress, threads);
  return std::make_shared<CubeMap>(size, source.channels(), std::move(faces), check);
}

std::shared_ptr<SphereMap> to_sphere(const EnvironmentMap& source, int size, const Mat3& eye_from_world,
                                     Progress* progress, int threads) {
  check_size("sphere map size", size, 1);
  check_rotation(eye_from_world, "sphere map view");
  Image image = Image::for_overwrite(size, size, source.channels());  // every texel is converted
  const SphereOut out{size, glm::transpose(eye_from_world)};
  const FiniteCheck check = convert_any(source, out, size, size, 1, image.data(), progress, threads);
  return std::make_shared<SphereMap>(std::move(image), eye_from_world, check);
}

std::shared_ptr<FlatMap> to_flat(const EnvironmentMap& source, int size, const FlatProjection& projection,
                                 Progress* progress, int threads) {
  if (projection.kind == Layout::Sphere) return to_sphere(source, size, projection.eye_from_world, progress, threads);
  check_size(concat(layout_name(projection.kind), " map size").c_str(), size, 1);
  const int width = projection.width_for(size);
  Image image = Image::for_overwrite(width, size, source.channels());  // every texel is converted
  // Validates the projection before the work; the converted image replaces this one's.
  make_flat_map(Image(width, size, 1), projection);
  const FiniteCheck check =
      convert_any(source, FlatOut{width, size, projection}, width, size, 1, image.data(), progress, threads);
  return make_flat_map(std::move(image), projection, check);
}

}  // namespace envmap
