// Errors, version and threads; exception translation to the classes in envmap/errors.py.
#include <pybind11/pybind11.h>

#include <exception>
#include <string>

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
  // Messages can quote bytes from a file (a JSON parser's "last read", a path); decoding them
  // strictly would replace the error with a UnicodeDecodeError, so escape what is not UTF-8.
  const std::string what = e.what();
  py::object message = py::reinterpret_steal<py::object>(
      PyUnicode_DecodeUTF8(what.data(), py::ssize_t(what.size()), "backslashreplace"));
  if (!message) throw py::error_already_set();
  PyErr_SetObject(cls.ptr(), message.ptr());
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
