// Bindings of cpp/envmap/material/.
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_material(py::module_& /*m*/) {}

}  // namespace envmap::bindings
