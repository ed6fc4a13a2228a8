// Bindings of cpp/envmap/geometry/.
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_geometry(py::module_& /*m*/) {}

}  // namespace envmap::bindings
