// Bindings of cpp/envmap/environment/prefilter.h: PrefilteredMap and the prefilter_ggx method of
// CubeMap and LatLongMap (added to the classes bind_environment() made).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/prefilter.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

std::shared_ptr<PrefilteredMap> prefilter(const EnvironmentMap& map, int levels, int samples,
                                          const std::optional<int>& size, int threads, bool filtered,
                                          const py::object& progress) {
  PrefilterOptions options;
  options.levels = levels;
  options.samples = samples;
  options.size = size;
  options.threads = threads;
  options.filtered = filtered;
  return run_job(
      [&](Progress& p) {
        PrefilterOptions o = options;
        o.progress = &p;
        return std::make_shared<PrefilteredMap>(prefilter_ggx(map, o));
      },
      progress);
}

std::string shape_of(const py::array& a) {
  return std::string(py::str(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))));
}

// dirs: anything numpy reads as an array of numbers (lists too).
py::array lookup(const PrefilteredMap& pm, const py::object& dirs_in, const py::object& alpha_in) {
  const auto dirs = CArray<float>::ensure(dirs_in);
  if (!dirs) throw InvalidArgument("dirs: expected an array of numbers of shape (..., 3)");
  if (dirs.ndim() < 1 || dirs.shape(dirs.ndim() - 1) != 3) {
    throw InvalidArgument(concat("dirs: expected an array of shape (..., 3), got shape ", shape_of(dirs)));
  }
  const std::size_t n = std::size_t(dirs.size()) / 3;
  const auto alpha = CArray<float>::ensure(alpha_in);
  if (!alpha || (alpha.size() != 1 && std::size_t(alpha.size()) != n)) {
    throw InvalidArgument(concat("alpha: expected a number or one value per direction (", n, ")"));
  }
  const float* d = dirs.data();
  const float* a = alpha.data();
  for (std::size_t k = 0; k < n; ++k) {
    const bool finite = std::isfinite(d[3 * k]) && std::isfinite(d[3 * k + 1]) && std::isfinite(d[3 * k + 2]);
    if (!finite || (d[3 * k] == 0.0f && d[3 * k + 1] == 0.0f && d[3 * k + 2] == 0.0f)) {
      throw InvalidArgument(concat("dirs: directions must be finite and non-zero; vector ", k,
                                   " (flat index) is ", finite ? "zero" : "not finite"));
    }
  }
  for (py::ssize_t k = 0; k < alpha.size(); ++k) {
    if (!(a[k] >= 0.0f && a[k] <= 1.0f)) {
      throw InvalidArgument(concat("alpha: expected values in [0, 1]; value ", k, " is ", a[k]));
    }
  }
  const int c = pm.channels();
  std::vector<py::ssize_t> shape(dirs.shape(), dirs.shape() + dirs.ndim());
  shape.back() = c;
  py::array_t<float> out(shape);
  float* o = out.mutable_data();
  const std::size_t step = alpha.size() > 1 ? 1 : 0;
  {
    py::gil_scoped_release release;
    parallel_for(n, 4096, 0, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k)
        pm.lookup_into(Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]), a[k * step], o + k * std::size_t(c));
    });
  }
  return out;
}

}  // namespace

void bind_prefilter(py::module_& m) {
  py::class_<PrefilteredMap, std::shared_ptr<PrefilteredMap>>(
      m, "PrefilteredMap",
      "GGX-prefiltered levels of an environment map (prefilter.h): level k for alpha = (k / (levels - 1))^2.")
      .def(py::init([](const std::vector<std::shared_ptr<EnvironmentMap>>& levels) {
             return std::make_shared<PrefilteredMap>(
                 std::vector<std::shared_ptr<const EnvironmentMap>>(levels.begin(), levels.end()));
           }),
           py::arg("levels"),
           "From its levels (maps of one layout and channel count), level k for alpha (k / (levels - 1))^2.")
      .def_property_readonly("levels", &PrefilteredMap::levels, "Number of levels.")
      .def_property_readonly("channels", &PrefilteredMap::channels, "Channels per texel.")
      .def(
          "alpha",
          [](const PrefilteredMap& pm, int k) {
            pm.level(k);  // range check
            return pm.alpha(k);
          },
          py::arg("k"), "GGX alpha of level k: (k / (levels - 1))^2.")
      .def(
          "level", [](const PrefilteredMap& pm, int k) { return std::const_pointer_cast<EnvironmentMap>(pm.level(k)); },
          py::arg("k"), "Level k as a map of the source's layout (CubeMap or LatLongMap).")
      .def(
          "save",
          [](const py::object& self, const py::object& directory) {
            return py::module_::import("envmap.prefiltered_io").attr("save_prefiltered")(self, directory);
          },
          py::arg("directory"),
          "Writes one EXR per level and prefiltered.json to `directory` (envmap.prefiltered_io); returns the "
          "paths written.")
      .def("lookup", &lookup, py::arg("dirs"), py::arg("alpha"),
           "(..., 3) world directions -> (..., channels) radiance prefiltered for roughness alpha (a number "
           "or one per direction, in [0, 1]): levels around sqrt(alpha) (levels - 1), bilinear, blended.");
  m.def("alpha_for_level", &alpha_for_level, py::arg("level"), py::arg("levels"),
        "GGX alpha of (fractional) level `level` of `levels`: (level / (levels - 1))^2.");
  m.def("level_for_alpha", &level_for_alpha, py::arg("alpha"), py::arg("levels"),
        "The level holding roughness alpha: sqrt(alpha) (levels - 1).");
  for (const char* name : {"CubeMap", "LatLongMap"}) {
    py::object cls = m.attr(name);
    cls.attr("prefilter_ggx") = py::cpp_function(
        &prefilter, py::name("prefilter_ggx"), py::is_method(cls), py::arg("levels") = 6, py::arg("samples") = 1024,
        py::arg("size") = py::none(), py::arg("threads") = 0, py::arg("filtered") = true, py::arg("progress") = py::none(),
        "The map convolved with GGX lobes of alpha (k / (levels - 1))^2, k < levels (N = V = R, filtered "
        "importance sampling; prefilter.h). size: level-0 face edge (cube) or rows (lat-long), default the "
        "map's; level k has max(1, size >> k). filtered=False: no mip selection (plain Karis; for comparison). progress: a callable taking the fraction done, or None.");
  }
}

}  // namespace envmap::bindings
