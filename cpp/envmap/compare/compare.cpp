#include "envmap/compare/compare.h"

#include <algorithm>
#include <cmath>

#include "envmap/compare/proxy_check.h"
#include "envmap/core/error.h"

namespace envmap {

std::array<LabelStats, kLabelCount> label_stats(const std::vector<float>& error,
                                                const std::vector<std::uint8_t>& labels) {
  if (error.size() != labels.size()) {
    throw InvalidArgument(concat("label_stats: ", error.size(), " errors but ", labels.size(), " labels"));
  }
  std::array<LabelStats, kLabelCount> stats{};
  std::array<double, kLabelCount> sums{};
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const unsigned code = labels[p];
    if (code >= unsigned(kLabelCount))
      throw InvalidArgument(concat("label_stats: label ", code, " at pixel ", p));
    LabelStats& s = stats[code];
    ++s.pixels;
    sums[code] += double(error[p]);
    s.max_error = std::max(s.max_error, double(error[p]));
  }
  const std::size_t objects = labels.size() - stats[std::size_t(Label::Background)].pixels;
  for (int code = 0; code < kLabelCount; ++code) {
    LabelStats& s = stats[std::size_t(code)];
    if (s.pixels > 0) s.mean_error = sums[std::size_t(code)] / double(s.pixels);
    if (code != int(Label::Background) && objects > 0) s.fraction = double(s.pixels) / double(objects);
  }
  return stats;
}

std::pair<RenderOptions, RenderOptions> comparison_options(const RenderOptions& options) {
  RenderOptions envmap = options;
  envmap.mode = Mode::EnvMap;
  envmap.aovs = AovSet();
  RenderOptions raytrace = options;
  raytrace.mode = Mode::Raytrace;
  raytrace.aovs = AovSet().add(Aov::Label).add(Aov::Flags);
  raytrace.probe = nullptr;
  if (options.probe && options.probe->parallax() != Parallax::None) {
    raytrace.aovs.add(Aov::Position).add(Aov::Normal).add(Aov::ObjectId).add(Aov::Depth);
  }
  validate(envmap);
  validate(raytrace);
  return {std::move(envmap), std::move(raytrace)};
}

Comparison compare_renders(RenderResult&& envmap, RenderResult&& raytrace, const Scene& scene,
                           const Camera& camera, const RenderOptions& options) {
  const Image* label = raytrace.aov(Aov::Label);
  const Image* flags = raytrace.aov(Aov::Flags);
  if (!label || !flags)
    throw InvalidArgument("compare_renders: the raytrace render lacks the label/flags AOVs");
  const int w = envmap.image.width(), h = envmap.image.height();
  if (raytrace.image.width() != w || raytrace.image.height() != h || envmap.image.channels() != 3 ||
      raytrace.image.channels() != 3) {
    throw InvalidArgument(concat("compare_renders: images differ in size: ", w, "x", h, " and ",
                                 raytrace.image.width(), "x", raytrace.image.height()));
  }
  Comparison out;
  out.envmap = std::move(envmap.image);
  out.raytrace = std::move(raytrace.image);  // its AOVs stay, for label_proxy_errors below
  const std::size_t n = out.envmap.pixel_count();
  const float* a = out.envmap.data();
  const float* b = out.raytrace.data();
  out.labels.resize(n);
  out.flags.resize(n);
  std::vector<float> error(n);
  for (std::size_t p = 0; p < n; ++p) {
    const float* x = a + 3 * p;
    const float* y = b + 3 * p;
    error[p] = (std::abs(x[0] - y[0]) + std::abs(x[1] - y[1]) + std::abs(x[2] - y[2])) / 3.0f;
    // The AOVs hold small integers, exactly representable as floats (labels < kLabelCount, flags < 2^kLabelCount).
    out.labels[p] = std::uint8_t(label->data()[p]);
    out.flags[p] = std::uint32_t(flags->data()[p]);
  }
  if (options.probe)
    label_proxy_errors(scene, camera, *options.probe, raytrace, options.threads, out.labels, out.flags);
  out.error = Image(w, h, 1);
  std::copy(error.begin(), error.end(), out.error.data());
  out.stats = label_stats(error, out.labels);
  out.object_pixels = n - out.stats[std::size_t(Label::Background)].pixels;
  return out;
}

Comparison compare(const Scene& scene, const Camera& camera, const RenderOptions& options,
                   Progress* progress) {
  // Both validated before the first render starts, so bad options cost no rendering.
  const auto [envmap, raytrace] = comparison_options(options);
  RenderResult first = render(scene, camera, envmap, progress);
  return compare_renders(std::move(first), render(scene, camera, raytrace, progress), scene, camera,
                         options);
}

}  // namespace envmap
