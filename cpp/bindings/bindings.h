#pragma once
// The bind_<module>() functions that module.cpp calls, one per C++ module.
#include <pybind11/pybind11.h>

namespace envmap::bindings {
void bind_core(pybind11::module_& m);
void bind_names(pybind11::module_& m);
void bind_image(pybind11::module_& m);
void bind_material(pybind11::module_& m);
void bind_dfg(pybind11::module_& m);
void bind_environment(pybind11::module_& m);
void bind_prefilter(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_render(pybind11::module_& m);
void bind_scene_file(pybind11::module_& m);
void bind_probe(pybind11::module_& m);
void bind_capture(pybind11::module_& m);
void bind_compare(pybind11::module_& m);
}  // namespace envmap::bindings
