// Bindings of cpp/envmap/compare/compare.h: compare(), the C++ side of envmap.compare in
// python/envmap/compare.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "render_options_args.h"
#include "envmap/compare/compare.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

template <typename T>
py::array plane(const std::vector<T>& values, int width, int height) {
  py::array_t<T> a({height, width});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

// The Python enum's spelling: envmap.Label.AGREE.
std::string upper(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::toupper(c)); });
  return name;
}

}  // namespace

void bind_compare(py::module_& m) {
  m.def(
      "compare",
      [](const Scene& scene, const Camera& camera, const py::object& filter, const py::object& spp,
         const py::object& threads, const py::object& max_depth, const py::object& probe,
         const py::object& progress, const py::object& fresnel, const py::object& seed) {
        const py::dict given(py::arg("filter") = filter, py::arg("spp") = spp, py::arg("threads") = threads,
                             py::arg("max_depth") = max_depth, py::arg("probe") = probe,
                             py::arg("fresnel") = fresnel, py::arg("seed") = seed);
        const RenderOptions options = render_options(RenderOptions{}, given, "compare");
        const auto [envmap_options, raytrace_options] = comparison_options(options);
        if (scene.objects().empty()) throw InvalidArgument("the scene has no objects to compare");
        // Two jobs, so that progress runs once from 0 to 1: the envmap render is the first half.
        auto half = [&progress](double offset) -> py::object {
          if (progress.is_none()) return py::none();
          return py::cpp_function([progress, offset](double f) { progress(offset + 0.5 * f); });
        };
        RenderResult first =
            run_job([&](Progress& p) { return render(scene, camera, envmap_options, &p); }, half(0.0));
        RenderResult second =
            run_job([&](Progress& p) { return render(scene, camera, raytrace_options, &p); }, half(0.5));
        Comparison c = compare_renders(std::move(first), std::move(second), scene, camera, options);
        py::dict stats;
        for (int code = 0; code < kLabelCount; ++code) {
          const LabelStats& s = c.stats[std::size_t(code)];
          stats[py::str(upper(label_name(Label(code))))] =
              py::dict(py::arg("pixels") = s.pixels, py::arg("fraction") = s.fraction,
                       py::arg("mean_error") = s.mean_error, py::arg("max_error") = s.max_error);
        }
        const int w = camera.width(), h = camera.height();
        py::dict out;
        out["envmap"] = array_from_image(std::move(c.envmap));
        out["raytrace"] = array_from_image(std::move(c.raytrace));
        out["error"] = array_from_image(std::move(c.error)).attr("reshape")(h, w);
        out["labels"] = plane(c.labels, w, h);
        out["flags"] = plane(c.flags, w, h);
        out["stats"] = stats;
        return out;
      },
      py::arg("scene"), py::arg("camera"), py::arg("filter") = "bilinear", py::arg("spp") = 1,
      py::arg("threads") = 0, py::arg("max_depth") = 8, py::arg("probe") = py::none(),
      py::arg("progress") = py::none(), py::arg("fresnel") = "split", py::arg("seed") = 0,
      "Renders envmap and raytrace modes alike and compares them (compare/compare.h); returns a dict of "
      "envmap, "
      "raytrace (H x W x 3), error (H x W float32), labels (H x W uint8), flags (H x W uint32) and stats "
      "(label name -> pixels, fraction, mean_error, max_error). The GIL is released while it runs; progress "
      "receives the fraction done of both renders (the envmap render is the first half).");
}

}  // namespace envmap::bindings
