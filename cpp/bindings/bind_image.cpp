// Bindings of cpp/envmap/image/: image files and tone mapping (python/envmap/imageio.py wraps them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "envmap/image/image_io.h"
#include "envmap/image/tonemap.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_image(py::module_& m) {
  m.def(
      "read_image",
      [](const std::string& path) {
        NamedImage named;
        {
          py::gil_scoped_release release;
          named = read_image_with_names(path);
        }
        py::dict attributes;
        for (const ImageAttribute& a : named.attributes) attributes[py::str(a.first)] = a.second;
        return py::make_tuple(array_from_image(std::move(named.image)), py::cast(named.channel_names),
                              attributes);
      },
      py::arg("path"),
      "Reads an image file; returns (H x W x C float32 linear array, channel names, {'envmap:...' "
      "attribute: value}). See image_io.h.");
  m.def(
      "write_image",
      [](const std::string& path, const py::array& image, const std::vector<std::string>& channel_names,
         const py::object& exposure, const std::string& tonemap) {
        const ToneMap tone = tone_map_from(exposure, tonemap);
        const Image copy = image_from_array(image, "image");
        py::gil_scoped_release release;
        write_image(path, copy, channel_names, tone);
      },
      py::arg("path"), py::arg("image"), py::arg("channel_names") = std::vector<std::string>{},
      py::arg("exposure") = 0.0, py::arg("tonemap") = "clip",
      "Writes an H x W or H x W x C float array atomically; 8-bit formats are tone-mapped (exposure in "
      "stops or 'auto', tone curve) and sRGB-encoded, linear formats (EXR, HDR, TIFF) are written as given.");
  m.def(
      "tonemap",
      [](const py::array& image, const py::object& exposure, const std::string& curve) {
        const ToneMap tone = tone_map_from(exposure, curve);
        Image copy = image_from_array(image, "image");
        {
          py::gil_scoped_release release;
          copy = tone_mapped(copy, tone);
        }
        return array_from_image(std::move(copy));
      },
      py::arg("image"), py::arg("exposure") = 0.0, py::arg("curve") = "clip",
      "Display values in [0, 1] (linear, before sRGB encoding) of an image: 2^exposure, then the curve, "
      "per colour channel (alpha untouched); see tonemap.h. Returns H x W x C float32.");
  m.def(
      "auto_exposure",
      [](const py::array& image) {
        const Image copy = image_from_array(image, "image");
        py::gil_scoped_release release;
        return auto_exposure(copy);
      },
      py::arg("image"), "The exposure (stops) that puts the image's 99th-percentile luminance at 1 (0 if it is 0).");
  m.def("is_linear_format", &is_linear_format, py::arg("path"),
        "True if envmap writes linear floats for this extension (EXR, HDR, TIFF).");
}

}  // namespace envmap::bindings
