#pragma once
// numpy <-> C++ conversions shared by the bind_*.cpp files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/types.h"
#include "envmap/image/image.h"

namespace envmap::bindings {

namespace py = pybind11;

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

}  // namespace envmap::bindings
