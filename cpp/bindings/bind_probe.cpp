// Bindings of environment/probe.h, probe/capture.h, probe/proxy_fit.h and the path labels of render/path_label.h
// (the C++ side of python/envmap/probe.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>

#include "bindings.h"
#include "render_options_args.h"
#include "envmap/core/error.h"
#include "envmap/probe/capture.h"
#include "envmap/probe/proxy_fit.h"
#include "envmap/render/path_label.h"
#include "envmap/environment/probe.h"
#include "envmap/scene_file/scene_file.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

py::array lookup_directions(const Probe& probe, const py::array& points, const py::array& dirs) {
  auto p = vec3_array<float>(points, "points");
  auto d = vec3_array<float>(dirs, "dirs");
  if (p.ndim() != d.ndim() || !std::equal(p.shape(), p.shape() + p.ndim(), d.shape())) {
    throw InvalidArgument("points and dirs must have the same shape (..., 3)");
  }
  py::array_t<float> out(shape_with_last(p, 3));
  const float* pp = p.data();
  const float* pd = d.data();
  float* po = out.mutable_data();
  const py::ssize_t n = p.size() / 3;
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Vec3 r = probe.lookup_direction(vec3_at(pp, k), vec3_at(pd, k));
      po[3 * k] = r.x;
      po[3 * k + 1] = r.y;
      po[3 * k + 2] = r.z;
    }
  }
  return out;
}

}  // namespace

void bind_probe(py::module_& m) {
  py::class_<Probe, std::shared_ptr<Probe>>(m, "Probe",
                                            "A captured map, its capture point and parallax proxy.")
      .def_static(
          "none",
          [](std::shared_ptr<EnvironmentMap> map, const py::object& at) {
            return std::make_shared<Probe>(std::move(map), vec3(at, "at", Finite::Unchecked));
          },
          py::arg("map"), py::arg("at"))
      .def_static(
          "box",
          [](std::shared_ptr<EnvironmentMap> map, const py::object& at, const py::object& lo,
             const py::object& hi) {
            return std::make_shared<Probe>(std::move(map), vec3(at, "at", Finite::Unchecked),
                                           BoxProxy{vec3(lo, "proxy min", Finite::Unchecked), vec3(hi, "proxy max", Finite::Unchecked)});
          },
          py::arg("map"), py::arg("at"), py::arg("min"), py::arg("max"))
      .def_static(
          "sphere",
          [](std::shared_ptr<EnvironmentMap> map, const py::object& at, const py::object& center,
             double radius) {
            return std::make_shared<Probe>(std::move(map), vec3(at, "at", Finite::Unchecked),
                                           SphereProxy{vec3(center, "proxy center", Finite::Unchecked), float(radius)});
          },
          py::arg("map"), py::arg("at"), py::arg("center"), py::arg("radius"))
      .def_property_readonly("map",
                             [](const Probe& p) { return std::const_pointer_cast<EnvironmentMap>(p.map()); })
      .def_property_readonly("at", [](const Probe& p) { return tuple3(p.at()); })
      .def_property_readonly("parallax", [](const Probe& p) { return parallax_name(p.parallax()); })
      .def_property_readonly("proxy",
                             [](const Probe& p) -> py::object {
                               switch (p.parallax()) {
                                 case Parallax::Box:
                                   return py::make_tuple(tuple3(p.box().min), tuple3(p.box().max));
                                 case Parallax::Sphere:
                                   return py::make_tuple(tuple3(p.sphere().center), p.sphere().radius);
                                 default:
                                   return py::none();
                               }
                             })
      .def_property_readonly(
          "declaration",
          [](const Probe& p) -> py::object {
            if (!p.declaration()) return py::none();
            return py::str(probe_declaration_json(*p.declaration()));
          },
          "The scene-file \"probe\" declaration it was captured from (canonical JSON text), or None.")
      .def("lookup_direction", &lookup_directions, py::arg("points"), py::arg("dirs"),
           "(..., 3) points and directions -> (..., 3) float32 (unnormalised) lookup directions.");
}

void bind_capture(py::module_& m) {
  m.def(
      "capture",
      [](const Scene& scene, const py::object& at, int size, bool exclude_objects, const py::object& filter,
         const py::object& max_depth, const py::object& spp, const py::object& threads,
         const py::object& progress, const py::object& fresnel, const py::object& seed) {
        const py::dict given(py::arg("mode") = "raytrace", py::arg("filter") = filter,
                             py::arg("max_depth") = max_depth, py::arg("spp") = spp, py::arg("threads") = threads,
                             py::arg("fresnel") = fresnel, py::arg("seed") = seed);
        const RenderOptions options = render_options(RenderOptions{}, given, "capture");
        const Vec3 point = vec3(at, "at", Finite::Unchecked);
        validate(options);
        return run_job([&](Progress& p) { return capture(scene, point, size, exclude_objects, options, &p); },
                       progress);
      },
      py::arg("scene"), py::arg("at"), py::arg("size"), py::arg("exclude_objects") = true,
      py::arg("filter") = "bilinear", py::arg("max_depth") = 8, py::arg("spp") = 1, py::arg("threads") = 0,
      py::arg("progress") = py::none(), py::arg("fresnel") = "split", py::arg("seed") = 0,
      "A size x size x 6 cube map of the scene raytraced from `at`.");
  m.def(
      "fit_box_proxy",
      [](const Scene& scene, const py::object& at, int size, int threads) {
        const Vec3 point = vec3(at, "at", Finite::Unchecked);
        BoxProxyFit fit;
        {
          const Scene::InUse in_use(scene);  // with the GIL held, as render()
          py::gil_scoped_release release;
          fit = fit_box_proxy(scene, point, size, threads);
        }
        return py::make_tuple(tuple3(fit.box.min), tuple3(fit.box.max), fit.open_fraction);
      },
      py::arg("scene"), py::arg("at"), py::arg("size") = 64, py::arg("threads") = 0,
      "(min, max, open_fraction): the box the environment surfaces visible from `at` bound, and "
      "the fraction of the sphere of directions that sees none (probe/proxy_fit.h).");
}

}  // namespace envmap::bindings
