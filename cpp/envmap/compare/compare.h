#pragma once
/// The comparison (docs/compare.md): the same pixels rendered in envmap mode (classic
/// environment mapping) and in raytrace mode (true multi-bounce ray tracing), with the SAME
/// camera rays, samples per pixel and environment filter, so that their difference measures
/// the approximation, not aliasing.
///
/// Per pixel (row-major, row 0 at the top):
///   error  = (|dR| + |dG| + |dB|) / 3 of envmap - raytrace, linear radiance;
///   label  = the raytrace render's path label (path_label.h: the first assumption of
///            environment mapping the pixel-centre path breaks);
///   flags  = the raytrace render's path flags (bit 1 << code of every broken assumption);
///   with a probe of box or sphere parallax, both then get the PROXY test of proxy_check.h
///   (PROXY replaces AGREE and PARALLAX where the probe's proxy disagrees with the scene).
/// Per label code: pixel count; fraction of object pixels (those labelled other than
/// Background; the fraction is 0 for Background itself and every fraction is 0 when there
/// are no object pixels, else the object labels' fractions sum to 1); mean and max error over
/// the label's pixels (0 when it has none). Sums are in double, pixel by pixel in row order,
/// so the statistics are deterministic.

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "envmap/core/progress.h"
#include "envmap/image/image.h"
#include "envmap/scene/camera.h"
#include "envmap/render/options.h"
#include "envmap/render/path_label.h"
#include "envmap/render/render.h"
#include "envmap/scene/scene.h"

namespace envmap {

/// The statistics of one label (see the top of the file).
struct LabelStats {
  std::size_t pixels = 0;
  double fraction = 0.0;  ///< of object pixels, in [0, 1]
  double mean_error = 0.0;
  double max_error = 0.0;
};

/// Both renders and the per-pixel and per-label comparison of docs/compare.md.
struct Comparison {
  Image envmap;                               ///< height x width x 3, linear RGB
  Image raytrace;                             ///< height x width x 3, linear RGB
  Image error;                                ///< height x width x 1
  std::vector<std::uint8_t> labels;           ///< width * height Label codes, row-major
  std::vector<std::uint32_t> flags;           ///< width * height flag masks, row-major
  std::array<LabelStats, kLabelCount> stats;  ///< indexed by Label code
  std::size_t object_pixels = 0;              ///< pixels not labelled Background
};

/// Renders both modes and compares them (see the top of the file). Of `options`, filter, spp,
/// threads and max_depth apply to both renders and probe to the envmap render (the raytrace
/// mode always sees the true scene); mode and aovs are ignored. Throws as render()
/// (InvalidArgument for invalid options or an empty scene, Cancelled). `progress`, if given,
/// is start()ed by each render in turn: the envmap render, then the raytrace render.
Comparison compare(const Scene& scene, const Camera& camera, const RenderOptions& options,
                   Progress* progress = nullptr);

/// The two renders' options that compare() uses: {envmap, raytrace} (the raytrace one asks for
/// the label and flags AOVs, and with a probe of box or sphere parallax also for those the
/// proxy test needs: position, normal, object_id, depth). Both validated (throws
/// InvalidArgument naming the field).
std::pair<RenderOptions, RenderOptions> comparison_options(const RenderOptions& options);

/// The comparison of two finished renders of `scene` through `camera` made with
/// comparison_options(options) (front ends that report the two renders' progress separately
/// call this). Throws InvalidArgument unless the images have the same size and `raytrace`
/// holds the AOVs comparison_options() asks for.
Comparison compare_renders(RenderResult&& envmap, RenderResult&& raytrace, const Scene& scene,
                           const Camera& camera, const RenderOptions& options);

/// The statistics of the arrays (error: one float per pixel), as compare() computes them.
/// Throws InvalidArgument unless both have the same length and every label is < kLabelCount.
std::array<LabelStats, kLabelCount> label_stats(const std::vector<float>& error,
                                                const std::vector<std::uint8_t>& labels);

}  // namespace envmap
