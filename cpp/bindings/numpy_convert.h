#pragma once
// numpy <-> C++ conversions shared by the bind_*.cpp files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/types.h"
#include "envmap/geometry/mesh.h"
#include "envmap/image/image.h"
#include "envmap/image/tonemap.h"

namespace envmap::bindings {

namespace py = pybind11;

/// A C-contiguous array of T converted from any array-like (numpy's forcecast).
template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

// ---- small vectors and matrices: one rule set, one error style ----
//
// Vectors: exactly N numbers in one dimension (any sequence or array); otherwise
// InvalidArgument "<what>: expected N numbers, got <repr>". Finite::Required also refuses NaN
// and infinities ("<what>: expected finite numbers, got <repr>"); Finite::Unchecked leaves
// them to a C++ constructor whose message names the field.

enum class Finite { Required, Unchecked };

template <std::size_t N>
std::array<double, N> numbers(const py::handle& value, const char* what, Finite finite = Finite::Required) {
  CArray<double> a;
  try {
    a = CArray<double>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || std::size_t(a.size()) != N) {
    throw InvalidArgument(concat(what, ": expected ", N, " numbers, got ", std::string(py::repr(value))));
  }
  std::array<double, N> out;
  std::copy(a.data(), a.data() + N, out.begin());
  if (finite == Finite::Required && !std::all_of(out.begin(), out.end(), [](double v) { return std::isfinite(v); }))
    throw InvalidArgument(concat(what, ": expected finite numbers, got ", std::string(py::repr(value))));
  return out;
}

inline DVec3 dvec3(const py::handle& value, const char* what, Finite finite = Finite::Required) {
  const auto v = numbers<3>(value, what, finite);
  return DVec3(v[0], v[1], v[2]);
}
inline Vec3 vec3(const py::handle& value, const char* what, Finite finite = Finite::Required) {
  return Vec3(dvec3(value, what, finite));
}
inline Vec2 vec2(const py::handle& value, const char* what) {
  const auto v = numbers<2>(value, what);
  return Vec2(float(v[0]), float(v[1]));
}
inline py::tuple tuple3(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

/// Vector k of an (n, 3) C-contiguous buffer.
template <typename T>
Vec3 vec3_at(const T* data, std::size_t k) {
  return Vec3(data[3 * k], data[3 * k + 1], data[3 * k + 2]);
}

/// An N x N GLM matrix (float or double) from an N x N array: numpy's M[row, column] is GLM's
/// m[column][row], so numpy `M @ p` and GLM `m * p` agree on column vectors. Anything else:
/// InvalidArgument "<what>: expected <expected>, got <repr>".
template <typename Matrix>
Matrix matrix_from_array(const py::handle& value, const char* what, const char* expected) {
  constexpr int n = Matrix::length();
  CArray<double> a;
  try {
    a = CArray<double>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != n) {
    throw InvalidArgument(concat(what, ": expected ", expected, ", got ", std::string(py::repr(value))));
  }
  using Scalar = typename Matrix::value_type;
  Matrix m;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) m[c][r] = Scalar(a.at(r, c));
  return m;
}

/// The N x N float64 array of a GLM matrix (the inverse of matrix_from_array).
template <typename Matrix>
py::array_t<double> array_from_matrix(const Matrix& m) {
  constexpr int n = Matrix::length();
  py::array_t<double> a({n, n});
  auto view = a.mutable_unchecked<2>();
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) view(r, c) = double(m[c][r]);
  return a;
}

/// Copies an H x W or H x W x C floating-point array into an Image (C = 1 for 2-D input).
/// `what` names the argument in error messages.
inline Image image_from_array(const py::array& array, const std::string& what) {
  if (!py::isinstance<py::array>(array) || !(array.dtype().kind() == 'f')) {
    throw InvalidArgument(concat(what, ": expected a float32 or float64 array of linear values, got dtype ",
                                 std::string(py::str(array.dtype()))));
  }
  if (array.ndim() != 2 && array.ndim() != 3) {
    throw InvalidArgument(concat(what, ": expected shape (H, W) or (H, W, C), got ", array.ndim(), " dimensions"));
  }
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  const int h = int(a.shape(0)), w = int(a.shape(1)), c = a.ndim() == 3 ? int(a.shape(2)) : 1;
  if (h < 1 || w < 1 || c < 1) {
    throw InvalidArgument(concat(what, ": image must be at least 1x1x1, got ", h, "x", w, "x", c));
  }
  Image image(w, h, c);
  std::copy(a.data(), a.data() + image.size(), image.data());
  return image;
}

/// Moves an Image into a new H x W x C float32 numpy array that owns it (no copy).
inline py::array array_from_image(Image&& image) {
  auto owned = std::make_unique<Image>(std::move(image));
  Image* raw = owned.get();
  py::capsule owner(owned.release(), [](void* p) { std::unique_ptr<Image>(static_cast<Image*>(p)); });
  return py::array_t<float>({py::ssize_t(raw->height()), py::ssize_t(raw->width()), py::ssize_t(raw->channels())},
                            raw->data(), owner);
}

/// A numpy view of an Image owned by `owner` (kept alive by the array); no copy.
inline py::array view_of_image(const Image& image, py::handle owner) {
  return py::array_t<float>({py::ssize_t(image.height()), py::ssize_t(image.width()), py::ssize_t(image.channels())},
                            image.data(), owner);
}

/// An (..., 3) array of T as a C-contiguous buffer; throws InvalidArgument naming `what` otherwise.
template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> vec3_array(const py::array& array, const std::string& what) {
  if (array.ndim() < 1 || array.shape(array.ndim() - 1) != 3) {
    throw InvalidArgument(concat(what, ": expected an array of shape (..., 3), got ", array.ndim(),
                                 " dimensions with last dimension ",
                                 array.ndim() ? array.shape(array.ndim() - 1) : 0));
  }
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(array);
}

/// The shape of `array` with its last dimension replaced by `last` (or dropped if last < 0).
inline std::vector<py::ssize_t> shape_with_last(const py::array& array, py::ssize_t last) {
  std::vector<py::ssize_t> shape(array.shape(), array.shape() + array.ndim());
  shape.pop_back();
  if (last >= 0) shape.push_back(last);
  return shape;
}

// ---- meshes ----

/// A Mesh from (N, 3) vertices, (M, 3) integer indices into them, and optional (None = absent)
/// (N, 3) normals (normalised here) and (N, 2) uvs, validated. Errors name the array, after
/// `what` and ": " if `what` is not empty.
inline Mesh mesh_from_arrays(const py::handle& vertices, const py::handle& indices, const py::handle& normals,
                             const py::handle& uvs, const std::string& what = "") {
  const std::string prefix = what.empty() ? std::string() : what + ": ";
  // (rows, width) of T; `rows` < 0: any number of rows.
  const auto table_of = [&](const py::handle& value, py::ssize_t rows, py::ssize_t width, const char* name,
                            const char* expected) {
    py::array raw;
    try {
      raw = py::array::ensure(value);
    } catch (const py::error_already_set&) {
    }
    if (!raw || raw.ndim() != 2 || raw.shape(1) != width || (rows >= 0 && raw.shape(0) != rows)) {
      const std::string got =
          raw ? std::string(py::str(raw.attr("shape"))) : std::string(py::repr(value)).substr(0, 80);
      throw InvalidArgument(concat(prefix, name, ": expected ", expected, ", got ", got));
    }
    return raw;
  };
  Mesh mesh;
  const auto v = CArray<float>::ensure(table_of(vertices, -1, 3, "vertices", "an array of shape (N, 3)"));
  for (py::ssize_t k = 0; k < v.shape(0); ++k) mesh.positions.push_back(vec3_at(v.data(), std::size_t(k)));
  const py::array raw_indices = table_of(indices, -1, 3, "indices", "an integer array of shape (M, 3)");
  const char kind = raw_indices.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw InvalidArgument(concat(prefix, "indices: expected an integer array of shape (M, 3), got dtype ",
                                 std::string(py::str(raw_indices.dtype()))));
  }
  const auto t = CArray<long long>::ensure(raw_indices);
  const long long* pt = t.data();
  for (py::ssize_t k = 0; k < 3 * t.shape(0); ++k) {
    if (pt[k] < 0 || pt[k] >= (long long)mesh.positions.size()) {
      throw InvalidArgument(concat(prefix, "indices: index ", pt[k], " at position ", k, " is out of range [0, ",
                                   mesh.positions.size(), ")"));
    }
  }
  for (py::ssize_t k = 0; k < t.shape(0); ++k)
    mesh.triangles.emplace_back(int(pt[3 * k]), int(pt[3 * k + 1]), int(pt[3 * k + 2]));
  if (!normals.is_none()) {
    const auto n = CArray<float>::ensure(
        table_of(normals, v.shape(0), 3, "normals", "an array of shape (N, 3), one (x, y, z) per vertex"));
    for (py::ssize_t k = 0; k < n.shape(0); ++k) {
      const Vec3 normal = vec3_at(n.data(), std::size_t(k));
      const float length = glm::length(normal);
      if (!(length > 0.0f) || !std::isfinite(length)) {
        throw InvalidArgument(concat(prefix, "normals: normal ", k, " must be finite and non-zero"));
      }
      mesh.normals.push_back(normal / length);
    }
  }
  if (!uvs.is_none()) {
    const auto u = CArray<float>::ensure(
        table_of(uvs, v.shape(0), 2, "uvs", "an array of shape (N, 2), one (u, v) per vertex"));
    for (py::ssize_t k = 0; k < u.shape(0); ++k) mesh.uvs.emplace_back(u.at(k, 0), u.at(k, 1));
  }
  validate(mesh, what.empty() ? "mesh" : what.c_str());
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

// ---- tone mapping ----

/// The ToneMap of Python's exposure (a finite number of stops, or the string "auto") and curve
/// name; InvalidArgument "exposure: ..." or the tone-curve table's "unknown tone curve" otherwise.
inline ToneMap tone_map_from(const py::handle& exposure, const std::string& curve) {
  ToneMap tonemap;
  tonemap.curve = kToneCurveNames.parse(curve);
  if (py::isinstance<py::str>(exposure)) {
    const std::string text = py::str(exposure);
    if (text != "auto") {
      throw InvalidArgument(concat("exposure: expected a finite number of stops or \"auto\", got \"", text, "\""));
    }
    tonemap.auto_exposure = true;
    return tonemap;
  }
  const bool number = !py::isinstance<py::bool_>(exposure) &&
                      (py::isinstance<py::float_>(exposure) || py::isinstance<py::int_>(exposure) ||
                       py::hasattr(exposure, "__float__"));
  const double value = number ? exposure.cast<double>() : 0.0;
  if (!number || !std::isfinite(value)) {
    throw InvalidArgument(concat("exposure: expected a finite number of stops or \"auto\", got ",
                                 std::string(py::repr(exposure))));
  }
  tonemap.exposure = float(value);
  return tonemap;
}

}  // namespace envmap::bindings
