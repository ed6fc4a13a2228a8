#include "envmap/render/render.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/memory_budget.h"
#include "envmap/core/parallel.h"
#include "envmap/render/envmap_renderer.h"
#include "envmap/render/fixed_function_renderer.h"
#include "envmap/render/raytrace_renderer.h"

namespace envmap {
namespace {

constexpr int kTilePixels = kTileSize * kTileSize;

struct Tile {
  int x0, y0, x1, y1;
  int width() const { return x1 - x0; }
  int pixels() const { return (x1 - x0) * (y1 - y0); }
};

void write_aovs(RenderResult& result, int x, int y, const ShadedSample& s) {
  auto put = [&](Aov aov, std::initializer_list<float> values) {
    Image& image = result.aovs[std::size_t(aov)];
    if (image.empty()) return;
    float* p = image.pixel(x, y);
    for (float v : values) *p++ = v;
  };
  put(Aov::Depth, {s.depth});
  put(Aov::Normal, {s.normal.x, s.normal.y, s.normal.z});
  put(Aov::Position, {s.position.x, s.position.y, s.position.z});
  put(Aov::ObjectId, {s.object_id});
  put(Aov::Direction, {s.direction.x, s.direction.y, s.direction.z});
  put(Aov::Uv, {s.uv.x, s.uv.y});
  put(Aov::Label, {float(s.label)});
  put(Aov::Flags, {float(s.flags)});
}

// Shades a tile's primary rays: one by one, or all at once where the renderer batches work
// over them (the map reads of the ray tracer and of environment mapping).
template <typename Renderer>
void shade_all(const Renderer& renderer, const Ray* rays, const std::optional<Hit>* hits, const SampleKey* keys,
               std::size_t count, ShadedSample* out, RenderProfile&) {
  for (std::size_t p = 0; p < count; ++p) out[p] = renderer.shade(rays[p], hits[p], keys[p]);
}
void shade_all(const RaytraceRenderer& renderer, const Ray* rays, const std::optional<Hit>* hits,
               const SampleKey* keys, std::size_t count, ShadedSample* out, RenderProfile& profile) {
  renderer.shade_many(rays, hits, keys, count, out, &profile);
}
void shade_all(const EnvmapRenderer& renderer, const Ray* rays, const std::optional<Hit>* hits,
               const SampleKey* keys, std::size_t count, ShadedSample* out, RenderProfile& profile) {
  renderer.shade_many(rays, hits, keys, count, out, &profile);
}

// A tile's rays, hits and samples (42 KB): made once per thread and reused by each tile it
// renders, which overwrites what it uses. parallel_for() calls its body once per tile, so
// buffers made per call were made per tile: their member initialisers cost 3 % of a render.
struct TileBuffers {
  std::array<Ray, kTilePixels> rays;
  std::array<std::optional<Hit>, kTilePixels> hits;
  std::array<SampleKey, kTilePixels> keys;
  std::array<ShadedSample, kTilePixels> samples;
  std::array<Color, kTilePixels> sum;
};

// This thread's TileBuffers. A tile's work runs no other tasks (it never waits on TBB), so no
// two tiles on one thread use them at once.
TileBuffers& thread_tile_buffers() {
  thread_local std::unique_ptr<TileBuffers> buffers = std::make_unique<TileBuffers>();
  return *buffers;
}

// One tile: for each sample index, the tile's rays are generated, intersected together
// (Embree's stream path) and shaded. The buffers are the thread's (thread_tile_buffers()), so no
// ray allocates; every pixel's samples are summed in the same order whatever the thread count.
template <typename Renderer>
void render_tile(const Renderer& renderer, const Camera& camera, const RenderOptions& options, const Tile& tile,
                 TileBuffers& buffers, RenderResult& result, RenderProfile& profile) {
  auto& [rays, hits, keys, samples, sum] = buffers;
  sum.fill(Color(0.0f));
  const int n = tile.pixels();
  const bool want_aovs = !options.aovs.empty();
  // spp > 1: one more pass through the pixel centres for the AOVs (k == spp).
  const int passes = options.spp + (want_aovs && options.spp > 1 ? 1 : 0);
  // Pixels are visited row by row (p = (y - y0) * width + (x - x0)) without per-pixel division.
  for (int k = 0; k < passes; ++k) {
    const ProfileClock::time_point start = ProfileClock::now();
    std::size_t p = 0;
    // Camera::ray()'s position in the pixel, the same for every pixel of the pass (the AOV
    // pass k == spp: the centre, sample 0 of 1).
    const Vec2 offset = k < options.spp ? Camera::sample_offset(k, options.spp) : Camera::sample_offset(0, 1);
    // A row's directions at once (vectorised), written into the rays field by field: copying
    // whole rays made their 16-byte loads wait on the smaller stores that built them. t_min and
    // t_max stay the defaults.
    const std::size_t width = std::size_t(tile.width());
    for (int y = tile.y0; y < tile.y1; ++y) {
      float dx[kTileSize], dy[kTileSize], dz[kTileSize];
      camera.row_directions(tile.x0, offset.x, float(y) + offset.y, width, dx, dy, dz);
      for (std::size_t i = 0; i < width; ++i, ++p) {
        rays[p].origin = camera.eye();
        rays[p].direction = Vec3(dx[i], dy[i], dz[i]);
      }
    }
    const ProfileClock::time_point generated = ProfileClock::now();
    renderer.accel().intersect_many(rays.data(), hits.data(), std::size_t(n));
    const ProfileClock::time_point intersected = ProfileClock::now();
    const bool aov_pass = want_aovs && (k == options.spp || options.spp == 1);
    p = 0;
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x, ++p)
        keys[p] = SampleKey{options.seed, std::uint32_t(y) * std::uint32_t(camera.width()) + std::uint32_t(x),
                            std::uint32_t(k)};
    shade_all(renderer, rays.data(), hits.data(), keys.data(), std::size_t(n), samples.data(), profile);
    p = 0;
    for (int y = tile.y0; y < tile.y1; ++y) {
      for (int x = tile.x0; x < tile.x1; ++x, ++p) {
        if (k < options.spp) sum[p] += samples[p].color;
        if (aov_pass) write_aovs(result, x, y, samples[p]);
      }
    }
    const ProfileClock::time_point shaded = ProfileClock::now();
    profile.generate_ns += nanoseconds(start, generated);
    profile.intersect_ns += nanoseconds(generated, intersected);
    profile.shade_ns += nanoseconds(intersected, shaded);
    profile.rays += double(n);
  }
  const float inverse_spp = 1.0f / float(options.spp);
  std::size_t p = 0;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x, ++p)
      result.image.set_rgb(x, y, options.spp == 1 ? sum[p] : sum[p] * inverse_spp);
}

template <typename Renderer>
void render_tiles(const Renderer& renderer, const Camera& camera, const RenderOptions& options, RenderResult& result,
                  Progress* progress) {
  const int tiles_x = (camera.width() + kTileSize - 1) / kTileSize;
  const int tiles_y = (camera.height() + kTileSize - 1) / kTileSize;
  std::mutex profile_mutex;  // taken once per chunk of tiles
  parallel_for(std::size_t(tiles_x) * std::size_t(tiles_y), 1, options.threads,
               [&](std::size_t begin, std::size_t end) {
                 RenderProfile profile;
                 TileBuffers& buffers = thread_tile_buffers();
                 for (std::size_t index = begin; index < end; ++index) {
                   throw_if_cancelled(progress);
                   const int tx = int(index % std::size_t(tiles_x)), ty = int(index / std::size_t(tiles_x));
                   const Tile tile{tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, camera.width()),
                                   std::min((ty + 1) * kTileSize, camera.height())};
                   render_tile(renderer, camera, options, tile, buffers, result, profile);
                   advance(progress, std::size_t(tile.pixels()));
                 }
                 const std::lock_guard<std::mutex> lock(profile_mutex);
                 result.profile += profile;
               });
}

}  // namespace

RenderResult render(const Scene& scene, const Camera& camera, const RenderOptions& options, Progress* progress) {
  validate(options);
  if (scene.environment()) scene.environment()->check_filter(options.filter);
  const Scene::InUse in_use(scene);  // the scene may not change under the render
  int floats_per_pixel = 3;
  for (int a = 0; a < kAovCount; ++a)
    if (options.aovs.contains(Aov(a))) floats_per_pixel += aov_channels(Aov(a));
  check_allocation(double(camera.width()) * camera.height() * floats_per_pixel * sizeof(float),
                   concat("a ", camera.width(), "x", camera.height(), " render (", floats_per_pixel,
                          " floats per pixel with its AOVs)"));
  if (progress) progress->start(std::size_t(camera.width()) * std::size_t(camera.height()));
  RenderResult result;
  // Every pixel of the image and of each AOV is written by its tile (render_tile: the AOVs in
  // one pass, a miss as ShadedSample's defaults), whose threads also fault the pages in.
  result.image = Image::for_overwrite(camera.width(), camera.height(), 3);
  for (int a = 0; a < kAovCount; ++a) {
    const Aov aov = Aov(a);
    if (options.aovs.contains(aov))
      result.aovs[std::size_t(a)] = Image::for_overwrite(camera.width(), camera.height(), aov_channels(aov));
  }
  switch (options.mode) {
    case Mode::EnvMap:
      render_tiles(EnvmapRenderer(scene, camera, options), camera, options, result, progress);
      break;
    case Mode::FixedFunction:
      render_tiles(FixedFunctionRenderer(scene, camera, options), camera, options, result, progress);
      break;
    case Mode::Raytrace:
      render_tiles(RaytraceRenderer(scene, camera, options), camera, options, result, progress);
      break;
    case Mode::Compare:
      throw InvalidArgument(
          "render mode \"compare\" makes two renders and their comparison: compare them (compare.h, "
          "envmap.compare, envmap compare) instead of rendering one");
  }
  return result;
}

}  // namespace envmap
