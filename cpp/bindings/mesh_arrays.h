#pragma once
// numpy <-> Mesh, shared by bind_geometry.cpp and any binding that takes meshes from Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/geometry/mesh.h"

namespace envmap::bindings {

namespace py = pybind11;

/// A Mesh from (N, 3) vertices, (M, 3) integer triangle indices and optional (N, 3) normals and
/// (N, 2) uvs (None = absent), validated; `what` names the mesh in error messages.
inline Mesh mesh_from_arrays(const py::handle& vertices, const py::handle& indices, const py::handle& normals,
                             const py::handle& uvs, const std::string& what) {
  const auto rows = [&](const py::handle& value, py::ssize_t width, const char* name) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 2 || a.shape(1) != width) {
      const std::string got =
          a ? std::string(py::str(a.attr("shape"))) : std::string(py::repr(value)).substr(0, 80);
      throw InvalidArgument(
          concat(what, ": ", name, " must be an array of shape (n, ", width, "), got ", got));
    }
    return a;
  };
  Mesh mesh;
  const auto v = rows(vertices, 3, "vertices");
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    mesh.positions.emplace_back(v.at(i, 0), v.at(i, 1), v.at(i, 2));
  const auto t = rows(indices, 3, "indices");
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    IVec3 tri;
    for (int k = 0; k < 3; ++k) {
      const double x = t.at(i, k);
      if (x != std::floor(x) || x < -1e9 || x > 1e9) {
        throw InvalidArgument(concat(what, ": indices[", i, "] must hold integers, got ", x));
      }
      tri[k] = int(x);
    }
    mesh.triangles.push_back(tri);
  }
  if (!normals.is_none()) {
    const auto n = rows(normals, 3, "normals");
    for (py::ssize_t i = 0; i < n.shape(0); ++i)
      mesh.normals.emplace_back(n.at(i, 0), n.at(i, 1), n.at(i, 2));
  }
  if (!uvs.is_none()) {
    const auto u = rows(uvs, 2, "uvs");
    for (py::ssize_t i = 0; i < u.shape(0); ++i) mesh.uvs.emplace_back(u.at(i, 0), u.at(i, 1));
  }
  validate(mesh, what.c_str());
  return mesh;
}

/// An (items, width) array of T from a vector of GLM vectors; None when `items` is empty.
template <typename T, typename Items>
py::object table(const Items& items, py::ssize_t width) {
  if (items.empty()) return py::none();
  py::array_t<T> a({py::ssize_t(items.size()), width});
  T* out = a.mutable_data();
  for (const auto& item : items)
    for (py::ssize_t k = 0; k < width; ++k) *out++ = T(item[int(k)]);
  return a;
}

/// (vertices float32 (N, 3), indices int32 (M, 3), normals float32 (N, 3) or None, uvs float32 (N, 2) or
/// None).
inline py::tuple arrays_from_mesh(const Mesh& mesh) {
  return py::make_tuple(table<float>(mesh.positions, 3), table<std::int32_t>(mesh.triangles, 3),
                        table<float>(mesh.normals, 3), table<float>(mesh.uvs, 2));
}

}  // namespace envmap::bindings
