// envmap-render: renders envmap scene files without Python. A thin main() over the library:
// load the scene file, apply the flags, render, write the image (and AOVs beside it).
// Errors print one line "envmap-render: error: ..." to stderr and exit with status 2.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <future>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/image/image_io.h"
#include "envmap/image/tonemap.h"
#include "envmap/render/overrides.h"
#include "envmap/render/render.h"
#include "envmap/render/render_output.h"
#include "envmap/scene_file/scene_file.h"

namespace {

struct Flags {
  std::string scene, output, mode, filter, fresnel;
  std::string exposure = "0", tonemap = "clip";
  bool tone_flags = false;  // --exposure or --tonemap given
  std::optional<int> width, height, spp, threads, max_depth;
  std::optional<std::uint32_t> seed;
  std::vector<std::string> aovs;
  bool quiet = false;
};

// Renders on a worker thread while this one draws the progress line on stderr.
envmap::RenderResult render_with_progress(const envmap::SceneFile& file, const envmap::Camera& camera,
                                          const envmap::RenderOptions& options, bool quiet) {
  envmap::Progress progress;
  auto job =
      std::async(std::launch::async, [&] { return envmap::render(file.scene, camera, options, &progress); });
  const auto start = std::chrono::steady_clock::now();
  while (job.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
    if (!quiet) std::fprintf(stderr, "\renvmap-render: %3d%%", int(100.0 * progress.fraction()));
  }
  std::optional<envmap::RenderResult> result;
  try {
    result = job.get();
  } catch (...) {
    if (!quiet) std::fputc('\n', stderr);  // end the progress line before the error line
    throw;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) {
    std::fprintf(stderr, "\renvmap-render: 100%% %dx%d in %.2f s\n", camera.width(), camera.height(),
                 seconds);
  }
  return std::move(*result);
}

// The flags given, as overrides of the scene file's settings; throws InvalidArgument for an
// unknown mode, filter or AOV name.
envmap::RenderOverrides overrides(const Flags& flags) {
  envmap::RenderOverrides o;
  if (!flags.mode.empty()) o.mode = envmap::parse_mode(flags.mode);
  if (!flags.filter.empty()) o.filter = envmap::parse_filter(flags.filter);
  o.spp = flags.spp;
  o.threads = flags.threads;
  o.max_depth = flags.max_depth;
  if (!flags.fresnel.empty()) o.fresnel = envmap::kFresnelModeNames.parse(flags.fresnel);
  o.seed = flags.seed;
  if (!flags.aovs.empty()) {
    o.aovs = envmap::AovSet();
    for (const std::string& name : flags.aovs) o.aovs->add(envmap::parse_aov(name));
  }
  o.width = flags.width;
  o.height = flags.height;
  return o;
}

int run(const Flags& flags) {
  // Fail before a long render if the image could not be written anyway.
  const std::filesystem::path folder = std::filesystem::absolute(flags.output).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw envmap::IoError(
        envmap::concat(flags.output, ": cannot write: folder '", folder.string(), "' does not exist"));
  }
  // Unknown extension, exposure or curve: fail before rendering.
  const bool linear = envmap::is_linear_format(flags.output);
  const envmap::ToneMap tonemap = envmap::parse_tone_map(flags.exposure, flags.tonemap);
  if (linear && flags.tone_flags) {
    std::cerr << "envmap-render: note: " << flags.output
              << " is a linear format; --exposure and --tonemap apply only to PNG/JPEG/BMP and are ignored\n";
  }
  std::vector<envmap::Aov> order;
  for (const std::string& name : flags.aovs) order.push_back(envmap::parse_aov(name));
  envmap::SceneFile file = envmap::load_scene(flags.scene);
  envmap::RenderOptions options = file.options;
  envmap::Camera camera = file.camera;
  envmap::apply(overrides(flags), camera, options, file.probe ? file.probe->probe : nullptr);
  const envmap::RenderResult result = render_with_progress(file, camera, options, flags.quiet);
  for (const std::string& path : envmap::write_render(flags.output, result, order, tonemap)) {
    if (!flags.quiet) std::cerr << "envmap-render: wrote " << path << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"envmap-render: render an envmap scene file (docs/scene-format.md); flags override the file"};
  app.set_version_flag("--version", std::string("envmap-render ") + ENVMAP_VERSION);
  Flags flags;
  app.add_option("scene", flags.scene, "scene file (JSON)")->required();
  app.add_option("-o,--output", flags.output, "output image: .exr (linear) or .png (sRGB)")->required();
  app.add_option("--mode", flags.mode, "envmap | fixed-function | raytrace");
  app.add_option("--filter", flags.filter, "nearest | bilinear | trilinear | area");
  app.add_option("--width", flags.width, "image width in pixels");
  app.add_option("--height", flags.height, "image height in pixels");
  app.add_option("--spp", flags.spp, "samples per pixel");
  app.add_option("--threads", flags.threads, "worker threads (0 = all)");
  app.add_option("--max-depth", flags.max_depth, "raytrace mode: most bounces");
  app.add_option("--fresnel", flags.fresnel,
                 "raytrace mode, glass: split (both lobes, deterministic) | sample (one, with probability F)");
  app.add_option("--seed", flags.seed, "raytrace mode with --fresnel sample: the random numbers' seed");
  app.add_option("--aov", flags.aovs,
                 "AOV to write beside the image (<output>.aovs.exr, in the order given): depth | normal | "
                 "position | object_id | direction | uv | label | flags; repeatable");
  auto* exposure = app.add_option("--exposure", flags.exposure,
                                  "exposure in stops (EV) or auto (99th-percentile luminance -> 1) for "
                                  "PNG/JPEG/BMP output; EXR/HDR/TIFF stay linear (default 0)");
  auto* tonemap = app.add_option("--tonemap", flags.tonemap,
                                 "tone curve for PNG/JPEG/BMP output: clip | reinhard | aces | hable (default clip)");
  app.add_flag("-q,--quiet", flags.quiet, "no progress or file list on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "envmap-render: error: " << e.what() << "\n";
    return 2;
  }
  flags.tone_flags = exposure->count() > 0 || tonemap->count() > 0;
  try {
    return run(flags);
  } catch (const envmap::Cancelled&) {
    std::cerr << "envmap-render: interrupted\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "envmap-render: error: " << e.what() << "\n";
    return 2;
  }
}
