#include "envmap/probe/capture.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "envmap/core/float_buffer.h"
#include "envmap/core/memory_budget.h"
#include "envmap/core/parallel.h"
#include "envmap/core/rng.h"
#include "envmap/environment/mapping.h"
#include "envmap/scene/camera.h"
#include "envmap/render/raytrace_renderer.h"

namespace envmap {

std::shared_ptr<CubeMap> capture(const Scene& scene, const Vec3& at, int size, bool exclude_objects,
                                 const RenderOptions& options, Progress* progress) {
  if (!(std::isfinite(at.x) && std::isfinite(at.y) && std::isfinite(at.z))) {
    throw InvalidArgument(concat("capture at must be finite, got (", at.x, ", ", at.y, ", ", at.z, ")"));
  }
  if (size < 1 || size > kMaxCaptureSize) {
    throw InvalidArgument(concat("capture size must be in [1, ", kMaxCaptureSize, "], got ", size));
  }
  RenderOptions trace_options = options;  // mode and AOVs do not apply to a capture
  trace_options.mode = Mode::Raytrace;
  trace_options.aovs = AovSet();
  trace_options.probe = nullptr;
  // Each ray's cone spread is set per texel below; the renderer's own is unused.
  const RaytraceRenderer tracer(scene, trace_options, 0.0f, exclude_objects);

  const std::size_t n = std::size_t(size), rows = 6 * n;
  check_allocation(double(rows) * double(n) * 3.0 * sizeof(float),
                   concat("a capture of 6 x ", size, "x", size, "x3 floats"));
  FloatBuffer faces(rows * n * 3);  // every texel written below
  if (progress) progress->start(rows * n);
  const float inverse_spp = 1.0f / float(options.spp);
  parallel_for(rows, 1, options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t row = begin; row < end; ++row) {
      throw_if_cancelled(progress);
      const int face = int(row / n), j = int(row % n);
      for (int i = 0; i < size; ++i) {
        Color sum(0.0f);
        for (int k = 0; k < options.spp; ++k) {
          const Vec2 st = (Vec2(float(i), float(j)) + Camera::sample_offset(k, options.spp)) / float(size);
          Ray ray;
          ray.origin = at;
          ray.direction = cube_dir(face, st);
          const SampleKey key{options.seed, std::uint32_t(row * n + std::size_t(i)), std::uint32_t(k)};
          sum += tracer.trace(ray, cube_texel_angle(size, 2.0f * st.x - 1.0f, 2.0f * st.y - 1.0f), key).color;
        }
        if (options.spp > 1) sum *= inverse_spp;
        float* texel = &faces[(row * n + std::size_t(i)) * 3];
        texel[0] = sum.r;
        texel[1] = sum.g;
        texel[2] = sum.b;
      }
      advance(progress, n);
    }
  });
  return std::make_shared<CubeMap>(size, 3, std::move(faces));
}

}  // namespace envmap
