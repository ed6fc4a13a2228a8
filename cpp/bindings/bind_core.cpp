// Errors, version and threads; exception translation to the classes in envmap/errors.py.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "envmap/core/error.h"
#include "envmap/core/parallel.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

// The Python classes live in envmap.errors (pure Python, so they can subclass both
// EnvmapError and the builtin ValueError/OSError); looked up only when an error is raised.
void raise_as(const char* class_name, const std::exception& e) {
  py::object cls = py::module_::import("envmap.errors").attr(class_name);
  PyErr_SetString(cls.ptr(), e.what());
}

}  // namespace

void bind_core(py::module_& m) {
  m.attr("__version__") = ENVMAP_VERSION;
  m.def("hardware_threads", &hardware_threads, "Number of hardware threads used when threads=0.");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const FileNotFound& e) {
      raise_as("EnvmapFileNotFoundError", e);
    } catch (const IoError& e) {
      raise_as("EnvmapIOError", e);
    } catch (const InvalidArgument& e) {
      raise_as("InvalidInputError", e);
    } catch (const Error& e) {
      raise_as("EnvmapError", e);
    }
  });
}

}  // namespace envmap::bindings
