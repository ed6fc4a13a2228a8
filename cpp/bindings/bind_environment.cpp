// Bindings of cpp/envmap/environment/.
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_environment(py::module_& /*m*/) {}

}  // namespace envmap::bindings
