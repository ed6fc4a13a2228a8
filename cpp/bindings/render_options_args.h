#pragma once
// RenderOptions from Python, parsed in one place: the envmap.RenderOptions class, the keyword
// arguments of render(), compare() and capture(), and the string settings of the scene-file
// bindings all go through set_render_option(). Callers then call validate().
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/probe.h"
#include "envmap/render/options.h"

namespace envmap::bindings {

namespace py = pybind11;

/// The names set_render_option() takes, in the order of envmap.RenderOptions(...).
inline const std::vector<std::string>& render_option_names() {
  static const std::vector<std::string> names = {"mode",    "filter", "spp",     "threads", "aovs", "max_depth",
                                                 "probe",   "fresnel", "seed", "environment_at_infinity"};
  return names;
}

/// An int from a Python int or numpy integer (not a bool); InvalidArgument
/// "<name>: expected an integer, got <repr>" otherwise.
inline int option_int(const py::handle& value, const char* name) {
  const bool integer = !py::isinstance<py::bool_>(value) &&
                       (py::isinstance<py::int_>(value) ||
                        py::isinstance(value, py::module_::import("numpy").attr("integer")));
  if (!integer) throw InvalidArgument(concat(name, ": expected an integer, got ", std::string(py::repr(value))));
  return py::int_(py::reinterpret_borrow<py::object>(value)).cast<int>();
}

/// A str; TypeError otherwise (as a str parameter of a bound function).
inline std::string option_str(const py::handle& value, const char* name) {
  if (!py::isinstance<py::str>(value))
    throw py::type_error(concat(name, ": expected a str, got ", std::string(py::repr(value))));
  return value.cast<std::string>();
}

/// An AovSet from one name or an iterable of names (each item converted with str()).
inline AovSet option_aovs(const py::handle& value) {
  AovSet aovs;
  if (py::isinstance<py::str>(value)) return aovs.add(parse_aov(value.cast<std::string>()));
  for (const py::handle item : py::iter(value)) aovs.add(parse_aov(std::string(py::str(item))));
  return aovs;
}

/// None, an envmap.Probe (its `_probe`) or the core Probe; InvalidArgument otherwise.
inline std::shared_ptr<const Probe> option_probe(const py::handle& value) {
  if (value.is_none()) return nullptr;
  py::object core = py::reinterpret_borrow<py::object>(value);
  if (!py::isinstance<Probe>(core) && py::hasattr(core, "_probe")) core = core.attr("_probe");
  if (!py::isinstance<Probe>(core)) {
    throw InvalidArgument(concat("probe: expected an envmap.Probe or None, got ",
                                 std::string(py::str(py::type::of(value).attr("__name__")))));
  }
  return core.cast<std::shared_ptr<Probe>>();
}

/// Sets the field `name` (one of render_option_names()) from a Python value. Throws
/// InvalidArgument for an unknown mode, filter or AOV (listing the valid names) or a
/// non-integer count, TypeError for an unknown name (naming `function`).
inline void set_render_option(RenderOptions& options, const std::string& name, const py::handle& value,
                              const char* function = "RenderOptions") {
  if (name == "mode") {
    options.mode = parse_mode(option_str(value, "mode"));
  } else if (name == "filter") {
    options.filter = parse_filter(option_str(value, "filter"));
  } else if (name == "spp") {
    options.spp = option_int(value, "spp");
  } else if (name == "threads") {
    options.threads = option_int(value, "threads");
  } else if (name == "max_depth") {
    options.max_depth = option_int(value, "max_depth");
  } else if (name == "aovs") {
    options.aovs = option_aovs(value);
  } else if (name == "probe") {
    options.probe = option_probe(value);
  } else if (name == "fresnel") {
    options.fresnel = kFresnelModeNames.parse(option_str(value, "fresnel"));
  } else if (name == "seed") {
    const int seed = option_int(value, "seed");
    if (seed < 0) throw InvalidArgument(concat("seed: expected an integer >= 0, got ", seed));
    options.seed = std::uint32_t(seed);
  } else if (name == "environment_at_infinity") {
    if (!py::isinstance<py::bool_>(value)) {
      throw InvalidArgument(concat("environment_at_infinity: expected True or False, got ", std::string(py::repr(value))));
    }
    options.environment_at_infinity = value.cast<bool>();
  } else {
    throw py::type_error(concat(function, "() got an unexpected keyword argument '", name, "'"));
  }
}

/// `base` with each (name, value) of `kwargs` set, in order; not validated.
inline RenderOptions render_options(RenderOptions base, const py::dict& kwargs, const char* function) {
  for (const auto& item : kwargs) set_render_option(base, item.first.cast<std::string>(), item.second, function);
  return base;
}

/// RenderOptions from the scene-file bindings' settings (strings and ints), by the same name
/// parsers; not validated.
inline RenderOptions render_options(const std::string& mode, const std::string& filter, int spp, int threads,
                                    int max_depth, const std::vector<std::string>& aovs = {}) {
  RenderOptions options;
  options.mode = parse_mode(mode);
  options.filter = parse_filter(filter);
  options.spp = spp;
  options.threads = threads;
  options.max_depth = max_depth;
  for (const std::string& name : aovs) options.aovs.add(parse_aov(name));
  return options;
}

/// The names of the AOVs in `aovs`, in Aov order.
inline std::vector<std::string> aov_names(const AovSet& aovs) {
  std::vector<std::string> names;
  for (int a = 0; a < kAovCount; ++a) {
    if (aovs.contains(Aov(a))) names.emplace_back(aov_name(Aov(a)));
  }
  return names;
}

}  // namespace envmap::bindings
