// Bindings of cpp/envmap/material/dfg_table.h: the split-sum DFG table and its lookup.
// python/envmap/dfg.py validates and broadcasts first.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <vector>

#include "bindings.h"
#include "envmap/core/error.h"
#include "envmap/material/dfg_table.h"

namespace py = pybind11;

namespace envmap::bindings {

void bind_dfg(py::module_& m) {
  m.attr("DFG_TABLE_SIZE") = kDfgTableSize;
  m.def(
      "dfg_table",
      [](int size, int threads) {
        std::vector<DfgValue> built;
        if (size != kDfgTableSize) {
          py::gil_scoped_release release;
          built = build_dfg_table(size, threads);
        }
        const std::vector<DfgValue>& t = size == kDfgTableSize ? dfg_table() : built;
        py::array_t<double> out({py::ssize_t(size), py::ssize_t(size), py::ssize_t(2)});
        double* p = out.mutable_data();
        for (std::size_t k = 0; k < t.size(); ++k) p[2 * k] = t[k].scale, p[2 * k + 1] = t[k].bias;
        return out;
      },
      py::arg("size"), py::arg("threads") = 0,
      "(size, size, 2) float64 DFG table: [i, j] = (scale, bias) at n.v_i, alpha_j (dfg_table.h).");
  m.def(
      "dfg_lookup",
      [](const py::array_t<double, py::array::c_style>& n_dot_v, const py::array_t<double, py::array::c_style>& alpha) {
        if (n_dot_v.ndim() != 1 || alpha.ndim() != 1 || n_dot_v.shape(0) != alpha.shape(0)) {
          throw InvalidArgument("dfg_lookup: expected two (N,) arrays");
        }
        const std::size_t count = std::size_t(n_dot_v.shape(0));
        py::array_t<double> out({py::ssize_t(count), py::ssize_t(2)});
        const double *pv = n_dot_v.data(), *pa = alpha.data();
        double* p = out.mutable_data();
        for (std::size_t k = 0; k < count; ++k) {
          const DfgValue d = dfg_lookup(pv[k], pa[k]);
          p[2 * k] = d.scale, p[2 * k + 1] = d.bias;
        }
        return out;
      },
      py::arg("n_dot_v"), py::arg("alpha"), "(N, 2) bilinear lookups in the cached DFG table.");
  m.def(
      "dfg_integral",
      [](double n_dot_v, double alpha) {
        const DfgValue d = dfg_integral(n_dot_v, alpha);
        return py::make_tuple(d.scale, d.bias);
      },
      py::arg("n_dot_v"), py::arg("alpha"), "(scale, bias) by the table's quadrature at one point.");
}

}  // namespace envmap::bindings
