// Bindings of cpp/envmap/render/.
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_render(py::module_& /*m*/) {}

}  // namespace envmap::bindings
