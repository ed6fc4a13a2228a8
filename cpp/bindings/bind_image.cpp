// Bindings of cpp/envmap/image/: image files (python/envmap/imageio.py wraps them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "envmap/image/image_io.h"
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
        return py::make_tuple(array_from_image(std::move(named.image)), py::cast(named.channel_names));
      },
      py::arg("path"),
      "Reads an image file; returns (H x W x C float32 linear array, channel names). See image_io.h.");
  m.def(
      "write_image",
      [](const std::string& path, const py::array& image, const std::vector<std::string>& channel_names) {
        const Image copy = image_from_array(image, "image");
        py::gil_scoped_release release;
        write_image(path, copy, channel_names);
      },
      py::arg("path"), py::arg("image"), py::arg("channel_names") = std::vector<std::string>{},
      "Writes an H x W or H x W x C float array atomically; 8-bit formats are sRGB-encoded.");
  m.def("is_linear_format", &is_linear_format, py::arg("path"),
        "True if envmap writes linear floats for this extension (EXR, HDR, TIFF).");
}

}  // namespace envmap::bindings
