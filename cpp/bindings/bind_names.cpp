// The name tables of every enum the front ends offer as choices (core/name_table.h), exported
// as envmap._core.NAMES = {kind: [names in table order]}; check_name raises the library's one
// message style for a name Python validates before calling in.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

#include "bindings.h"
#include "envmap/core/name_table.h"
#include "envmap/environment/builtin_environments.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/probe.h"
#include "envmap/environment/map_io.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/image/tonemap.h"
#include "envmap/material/material.h"
#include "envmap/render/options.h"
#include "envmap/render/path_label.h"
#include "envmap/scene/scene.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

struct Kind {
  std::string what;  // the table's own word for messages
  std::vector<std::string> names;
};

template <typename Table>
Kind kind_of(const Table& table) {
  return {table.what(), table.names()};
}

// Python's key for each table: one line per enum.
const std::map<std::string, Kind>& kinds() {
  static const std::map<std::string, Kind> all{
      {"aov", kind_of(kAovNames)},
      {"builtin_environment", kind_of(kBuiltinEnvironmentNames)},
      {"file_layout", kind_of(kFileLayoutNames)},
      {"filter", kind_of(kFilterNames)},
      {"fresnel", kind_of(kFresnelModeNames)},
      {"label", kind_of(kLabelNames)},
      {"map_layout", kind_of(kLayoutNames)},
      {"material", kind_of(kMaterialKindNames)},
      {"mode", kind_of(kModeNames)},
      {"object", kind_of(kObjectTypeNames)},
      {"parallax", kind_of(kParallaxNames)},
      {"role", kind_of(kRoleNames)},
      {"sh_window", kind_of(kShWindowNames)},
      {"surface_mapping", kind_of(kSurfaceMappingNames)},
      {"texenv", kind_of(kTexEnvNames)},
      {"texgen", kind_of(kTexGenNames)},
      {"tone_curve", kind_of(kToneCurveNames)},
  };
  return all;
}

}  // namespace

void bind_names(py::module_& m) {
  py::dict names;
  for (const auto& [key, kind] : kinds()) names[py::str(key)] = py::tuple(py::cast(kind.names));
  m.attr("NAMES") = names;
  m.def(
      "check_name",
      [](const std::string& kind, const std::string& name, const std::string& prefix) {
        const auto it = kinds().find(kind);
        if (it == kinds().end()) throw InvalidArgument(concat("no name table called \"", kind, "\""));
        for (const std::string& valid : it->second.names)
          if (valid == name) return;
        throw InvalidArgument(prefix + unknown_name_message(it->second.what, name, it->second.names));
      },
      py::arg("kind"), py::arg("name"), py::arg("prefix") = "",
      "Raises InvalidInputError (prefixed by `prefix`) unless `name` is in the table `kind` of NAMES.");
}

}  // namespace envmap::bindings
