// Bindings of cpp/envmap/material/: the direction maths and the surface texture mappings,
// vectorised over C-contiguous numpy arrays. python/envmap/optics.py and mapping.py validate,
// broadcast and normalise first; these check only shapes, so a private caller cannot overrun.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "bindings.h"
#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/material/optics.h"
#include "envmap/material/texture_mapping.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

template <typename T>
using Array = py::array_t<T, py::array::c_style>;

// Elementwise loops give the same result for any chunking. Below one grain the loop is cheaper
// than releasing the GIL and waking threads, so only larger arrays go parallel, GIL released.
constexpr std::size_t kGrain = std::size_t(1) << 14;

template <typename F>
void for_each_index(std::size_t count, const F& f) {
  if (count <= kGrain) {
    for (std::size_t k = 0; k < count; ++k) f(k);
    return;
  }
  py::gil_scoped_release release;
  parallel_for(count, kGrain, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) f(k);
  });
}

// Rows of an (N, cols) array, or of an (N,) array when cols == 0.
std::size_t rows(const py::array& a, py::ssize_t cols, const char* what) {
  const bool ok = cols > 0 ? a.ndim() == 2 && a.shape(1) == cols : a.ndim() == 1;
  if (!ok) {
    throw InvalidArgument(concat(what, ": expected a C-contiguous array of shape (N", cols > 0 ? ", " : "",
                                 cols > 0 ? std::to_string(cols) : std::string(), ")"));
  }
  return std::size_t(a.shape(0));
}

std::size_t same_rows(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw InvalidArgument(concat(what, ": expected ", a, " rows, got ", b));
  return a;
}

template <typename T>
glm::vec<3, T> load3(const T* p, std::size_t k) {
  return {p[3 * k], p[3 * k + 1], p[3 * k + 2]};
}

template <typename T>
void store(T* p, std::size_t k, const glm::vec<3, T>& v) {
  p[3 * k] = v.x, p[3 * k + 1] = v.y, p[3 * k + 2] = v.z;
}

template <typename T>
Array<T> reflect_batch(const Array<T>& i, const Array<T>& n) {
  const std::size_t count = same_rows(rows(i, 3, "i"), rows(n, 3, "n"), "n");
  Array<T> out({py::ssize_t(count), py::ssize_t(3)});
  const T *pi = i.data(), *pn = n.data();
  T* po = out.mutable_data();
  for_each_index(count, [&](std::size_t k) { store(po, k, envmap::reflect(load3(pi, k), load3(pn, k))); });
  return out;
}

template <typename T>
std::pair<Array<T>, Array<bool>> refract_batch(const Array<T>& i, const Array<T>& n, const Array<T>& eta) {
  const std::size_t count = same_rows(rows(i, 3, "i"), rows(n, 3, "n"), "n");
  same_rows(count, rows(eta, 0, "eta"), "eta");
  Array<T> out({py::ssize_t(count), py::ssize_t(3)});
  Array<bool> tir({py::ssize_t(count)});
  const T *pi = i.data(), *pn = n.data(), *pe = eta.data();
  T* po = out.mutable_data();
  bool* pt = tir.mutable_data();
  for_each_index(count, [&](std::size_t k) {
    const Refraction<T> r = envmap::refract(load3(pi, k), load3(pn, k), pe[k]);
    store(po, k, r.direction);
    pt[k] = r.tir;
  });
  return {std::move(out), std::move(tir)};
}

// fresnel() or schlick() over three (N,) arrays.
template <typename T, T (*Reflectance)(T, T, T)>
Array<T> reflectance_batch(const Array<T>& cos_i, const Array<T>& n1, const Array<T>& n2) {
  const std::size_t count = rows(cos_i, 0, "cos_i");
  same_rows(count, rows(n1, 0, "n1"), "n1");
  same_rows(count, rows(n2, 0, "n2"), "n2");
  Array<T> out({py::ssize_t(count)});
  const T *pc = cos_i.data(), *p1 = n1.data(), *p2 = n2.data();
  T* po = out.mutable_data();
  for_each_index(count, [&](std::size_t k) { po[k] = Reflectance(pc[k], p1[k], p2[k]); });
  return out;
}

// A texture mapping of (N, 3) float32 positions (and normals) to (N, 2) float32 (u, v).
template <typename F>
Array<float> uv_batch(std::size_t count, const F& uv_of) {
  Array<float> out({py::ssize_t(count), py::ssize_t(2)});
  float* po = out.mutable_data();
  for_each_index(count, [&](std::size_t k) {
    const Vec2 uv = uv_of(k);
    po[2 * k] = uv.x, po[2 * k + 1] = uv.y;
  });
  return out;
}

template <typename T>
void bind_optics(py::module_& m) {
  m.def("reflect", &reflect_batch<T>, py::arg("i"), py::arg("n"));
  m.def("refract", &refract_batch<T>, py::arg("i"), py::arg("n"), py::arg("eta"));
  m.def("fresnel", &reflectance_batch<T, &fresnel<T>>, py::arg("cos_i"), py::arg("n1"), py::arg("n2"));
  m.def("schlick", &reflectance_batch<T, &schlick<T>>, py::arg("cos_i"), py::arg("n1"), py::arg("n2"));
}

}  // namespace

void bind_material(py::module_& m) {
  // double first: a caller passing another dtype is converted to the exact overload.
  bind_optics<double>(m);
  bind_optics<float>(m);

  m.def("ior_presets", [] {
    py::list presets;
    for (const IorPreset& p : kIorPresets) presets.append(py::make_tuple(p.name, p.value));
    return presets;
  });

  m.def(
      "cylindrical_uv",
      [](const Array<float>& points, float z_min, float height) {
        const CylindricalMapping mapping{z_min, height};
        validate(mapping);
        const float* p = points.data();
        return uv_batch(rows(points, 3, "points"), [&](std::size_t k) { return cylindrical_uv(load3(p, k), mapping); });
      },
      py::arg("points"), py::arg("z_min"), py::arg("height"));

  m.def(
      "spherical_uv",
      [](const Array<float>& points, float theta_min, float theta_max, float phi_min, float phi_max) {
        const SphericalMapping mapping{theta_min, theta_max, phi_min, phi_max};
        validate(mapping);
        const float* p = points.data();
        return uv_batch(rows(points, 3, "points"), [&](std::size_t k) { return spherical_uv(load3(p, k), mapping); });
      },
      py::arg("points"), py::arg("theta_min"), py::arg("theta_max"), py::arg("phi_min"), py::arg("phi_max"));

  m.def(
      "cubic_uv",
      [](const Array<float>& points, const Array<float>& normals, std::array<float, 3> lower,
         std::array<float, 3> upper) {
        const CubicMapping mapping{{lower[0], lower[1], lower[2]}, {upper[0], upper[1], upper[2]}};
        validate(mapping);
        const std::size_t count = same_rows(rows(points, 3, "points"), rows(normals, 3, "normals"), "normals");
        const float *p = points.data(), *n = normals.data();
        Array<std::int8_t> faces({py::ssize_t(count)});
        std::int8_t* pf = faces.mutable_data();
        Array<float> uv = uv_batch(count, [&](std::size_t k) {
          pf[k] = std::int8_t(cubic_face(load3(n, k)));
          return cubic_uv(load3(p, k), load3(n, k), mapping);
        });
        return py::make_tuple(faces, uv);
      },
      py::arg("points"), py::arg("normals"), py::arg("lower"), py::arg("upper"));
}

}  // namespace envmap::bindings
