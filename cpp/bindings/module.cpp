// envmap._core: one bind_<module>() per C++ module, each in its own file.
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "envmap's C++ core. Use the `envmap` package, which wraps this module.";
  envmap::bindings::bind_core(m);
  envmap::bindings::bind_names(m);
  envmap::bindings::bind_image(m);
  envmap::bindings::bind_material(m);
  envmap::bindings::bind_dfg(m);
  envmap::bindings::bind_environment(m);
  envmap::bindings::bind_prefilter(m);
  envmap::bindings::bind_geometry(m);
  // Types before the functions that name them, so docstrings show Python types: Probe (an
  // argument of render) before render; capture (which takes a Scene) after it.
  envmap::bindings::bind_probe(m);
  envmap::bindings::bind_render(m);
  envmap::bindings::bind_capture(m);
  envmap::bindings::bind_scene_file(m);
  envmap::bindings::bind_compare(m);
}
