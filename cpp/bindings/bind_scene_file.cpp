// Bindings of scene_file/scene_file.h and environment/builtin_environments.h (wrapped by
// python/envmap/scene_io.py). File work runs with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <memory>
#include <optional>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "render_options_args.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/render/render_output.h"
#include "envmap/scene_file/scene_file.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

py::dict options_dict(const RenderOptions& options) {
  py::list aovs;
  for (int k = 0; k < kAovCount; ++k) {
    if (options.aovs.contains(Aov(k))) aovs.append(aov_name(Aov(k)));
  }
  py::dict d;
  d["mode"] = mode_name(options.mode);
  d["filter"] = filter_name(options.filter);
  d["spp"] = options.spp;
  d["threads"] = options.threads;
  d["max_depth"] = options.max_depth;
  d["aovs"] = aovs;
  d["fresnel"] = kFresnelModeNames.name(options.fresnel);
  d["seed"] = options.seed;
  if (options.environment_at_infinity) d["environment_at_infinity"] = true;  // only when set
  return d;
}

RenderOptions options_from(const std::string& mode, const std::string& filter, int spp, int threads,
                           const std::vector<std::string>& aovs, int max_depth, const std::string& fresnel,
                           std::uint32_t seed) {
  RenderOptions options = render_options(mode, filter, spp, threads, max_depth, aovs);
  options.fresnel = kFresnelModeNames.parse(fresnel);
  options.seed = seed;
  validate(options);
  return options;
}

ImageSource source_from(const std::string& builtin, int width, const std::string& file,
                        const std::string& layout, bool mirror) {
  if (builtin.empty() == file.empty()) throw InvalidArgument("give exactly one of builtin= and file=");
  ImageSource source;
  source.builtin = builtin;
  source.width = width;
  source.file = file;
  source.layout = layout.empty() ? (builtin.empty() ? "auto" : "latlong") : layout;
  source.mirror = mirror;
  return source;
}

// (scene, camera, options, probe): probe None, or {probe, declaration (JSON text), hash,
// cache_file, from_cache}. options carries no probe (the Python side adds it).
py::tuple scene_file_tuple(SceneFile file) {
  py::object probe = py::none();
  if (file.probe) {
    py::dict d;
    d["probe"] = std::const_pointer_cast<Probe>(file.probe->probe);
    d["declaration"] = probe_declaration_json(file.probe->declaration);
    d["hash"] = file.probe->hash;
    d["cache_file"] = file.probe->cache_file;
    d["from_cache"] = file.probe->from_cache;
    probe = d;
  }
  return py::make_tuple(py::cast(std::move(file.scene)), py::cast(file.camera), options_dict(file.options),
                        probe);
}

std::optional<ProbeDeclaration> declaration_from(const std::string& probe) {
  if (probe.empty()) return std::nullopt;
  return parse_probe_declaration(probe, "probe");
}

}  // namespace

void bind_scene_file(py::module_& m) {
  m.def(
      "load_scene",
      [](const std::string& path) {
        SceneFile file = [&] {
          py::gil_scoped_release release;
          return load_scene(path);
        }();
        return scene_file_tuple(std::move(file));
      },
      py::arg("path"),
      "Reads a scene file: (Scene, Camera, {mode, filter, spp, threads, max_depth, aovs}, probe info or None).");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& name, const std::string& base_dir) {
        SceneFile file = [&] {
          py::gil_scoped_release release;
          return parse_scene(text, name, base_dir);
        }();
        return scene_file_tuple(std::move(file));
      },
      py::arg("text"), py::arg("name") = "<string>", py::arg("base_dir") = ".",
      "As load_scene, from JSON text; `name` labels errors, `base_dir` resolves relative paths.");
  m.def(
      "save_scene",
      [](const std::string& path, const Scene& scene, const Camera& camera, const std::string& mode,
         const std::string& filter, int spp, int threads, const std::vector<std::string>& aovs,
         int max_depth, const std::string& probe, const std::string& fresnel, std::uint32_t seed) {
        const RenderOptions options = options_from(mode, filter, spp, threads, aovs, max_depth, fresnel, seed);
        const std::optional<ProbeDeclaration> declaration = declaration_from(probe);
        py::gil_scoped_release release;
        save_scene(path, scene, camera, options, declaration);
      },
      py::arg("path"), py::arg("scene"), py::arg("camera"), py::arg("mode") = "envmap",
      py::arg("filter") = "bilinear", py::arg("spp") = 1, py::arg("threads") = 0,
      py::arg("aovs") = std::vector<std::string>{}, py::arg("max_depth") = 8, py::arg("probe") = "",
      py::arg("fresnel") = "split", py::arg("seed") = 0,
      "Writes a canonical scene file (environment/texture side files beside it when needed); `probe`: "
      "a probe declaration as JSON text, or empty.");
  m.def(
      "scene_to_json",
      [](const Scene& scene, const Camera& camera, const std::string& base_dir, const std::string& mode,
         const std::string& filter, int spp, int threads, const std::vector<std::string>& aovs,
         int max_depth, const std::string& probe, const std::string& fresnel, std::uint32_t seed) {
        return scene_to_json(scene, camera, options_from(mode, filter, spp, threads, aovs, max_depth, fresnel, seed),
                             base_dir, "", declaration_from(probe));
      },
      py::arg("scene"), py::arg("camera"), py::arg("base_dir") = ".", py::arg("mode") = "envmap",
      py::arg("filter") = "bilinear", py::arg("spp") = 1, py::arg("threads") = 0,
      py::arg("aovs") = std::vector<std::string>{}, py::arg("max_depth") = 8, py::arg("probe") = "",
      py::arg("fresnel") = "split", py::arg("seed") = 0,
      "The canonical scene-file JSON text (no side files).");
  m.def("probe_cache_dir", &probe_cache_dir,
        "Where declared probes are cached: $ENVMAP_CACHE_DIR, $XDG_CACHE_HOME/envmap/probes or "
        "$HOME/.cache/envmap/probes (\"\" if none is set).");
  m.def(
      "write_render",
      [](const std::string& path, const py::array& image, const py::dict& aovs, const py::object& exposure,
         const std::string& tonemap) {
        const ToneMap tone = tone_map_from(exposure, tonemap);
        RenderResult result;
        result.image = image_from_array(image, "image");
        std::vector<Aov> order;
        for (const auto& item : aovs) {
          const std::string name = py::str(item.first);
          order.push_back(parse_aov(name));
          result.aovs[std::size_t(order.back())] = image_from_array(item.second.cast<py::array>(), name);
        }
        py::gil_scoped_release release;
        return write_render(path, result, order, tone);
      },
      py::arg("path"), py::arg("image"), py::arg("aovs") = py::dict(), py::arg("exposure") = 0.0,
      py::arg("tonemap") = "clip",
      "Writes a render as envmap-render does: the image (tone-mapped if 8-bit), and its AOVs in "
      "'<stem>.aovs.exr' in the dict's order (label, flags, object_id as int32 channels); returns the paths.");
  m.def("aov_path", &aov_path, py::arg("path"),
        "The AOV file written beside a render's image at `path`: '<path without extension>.aovs.exr'.");
  m.def(
      "make_environment",
      [](const std::string& builtin, int width, const std::string& file, const std::string& layout,
         bool mirror) {
        const ImageSource source = source_from(builtin, width, file, layout, mirror);
        py::gil_scoped_release release;
        return std::const_pointer_cast<EnvironmentMap>(make_environment(source));
      },
      py::arg("builtin") = "", py::arg("width") = 1024, py::arg("file") = "", py::arg("layout") = "",
      py::arg("mirror") = false,
      "An environment map from a built-in (layout latlong|cube|sphere) or a file, remembered so that "
      "save_scene writes it by reference.");
  m.def(
      "builtin_environment",
      [](const std::string& name, int width) {
        Image image = [&] {
          py::gil_scoped_release release;
          return builtin_environment(name, width);
        }();
        return array_from_image(std::move(image));
      },
      py::arg("name"), py::arg("width"),
      "The C++ built-in environment `name` as a W/2 x W x 3 lat-long array.");
  m.def(
      "builtin_texture",
      [](const std::string& name, int width, const std::string& layout) {
        ImageSource source;
        source.builtin = name;
        source.width = width;
        source.layout = layout;
        std::shared_ptr<const Image> image = [&] {
          py::gil_scoped_release release;
          return make_texture(source);
        }();
        return array_from_image(Image(*image));
      },
      py::arg("name"), py::arg("width"), py::arg("layout") = "latlong",
      "A built-in as a texture image: its lat-long map, or (layout='sphere') its sphere map seen from +z.");
}

}  // namespace envmap::bindings
