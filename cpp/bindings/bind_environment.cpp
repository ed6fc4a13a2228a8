// Bindings of cpp/envmap/environment/: conventions (vectorised), maps, conversions, files.
// python/envmap/environment_maps.py wraps them with typed signatures.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bindings.h"
#include "envmap/core/parallel.h"
#include "envmap/core/transform.h"
#include "envmap/environment/convert.h"
#include "envmap/environment/map_io.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/sampling.h"
#include "envmap/environment/sh_irradiance.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

// True for float32 input (kept float32), false for other floats (computed in float64);
// anything else is rejected naming the argument.
bool is_float32(const py::array& array, const char* what) {
  if (array.dtype().kind() != 'f') {
    throw InvalidArgument(concat(what, ": expected a float32 or float64 array, got dtype ",
                                 std::string(py::str(array.dtype()))));
  }
  return array.dtype().itemsize() == 4;
}

template <typename T>
CArray<T> last_dim(const py::array& array, py::ssize_t k, const char* what) {
  if (array.ndim() < 1 || array.shape(array.ndim() - 1) != k) {
    throw InvalidArgument(concat(what, ": expected an array of shape (..., ", k, "), got shape ",
                                 std::string(py::str(py::cast(std::vector<py::ssize_t>(
                                     array.shape(), array.shape() + array.ndim()))))));
  }
  return CArray<T>::ensure(array);
}

// Throws naming `what` and the flat index of the first vector that is non-finite (or zero, for
// directions).
template <typename T>
void check_vectors(const T* v, std::size_t count, int dim, bool direction, const char* what,
                   std::size_t first_index = 0) {
  for (std::size_t k = 0; k < count; ++k) {
    bool finite = true, zero = true;
    for (int c = 0; c < dim; ++c) {
      const T x = v[k * std::size_t(dim) + std::size_t(c)];
      finite = finite && std::isfinite(x);
      zero = zero && x == T(0);
    }
    if (!finite || (direction && zero)) {
      throw InvalidArgument(
          concat(what, ": ", direction ? "directions must be finite and non-zero" : "values must be finite",
                 "; vector ", first_index + k, " (flat index) is ", finite ? "zero" : "not finite"));
    }
  }
}

// out[..., out_dim] = f(in[..., in_dim]) in the input's precision (float32 or float64).
template <int InDim, int OutDim, typename F32, typename F64>
py::array map_vectors(const py::array& input, bool direction, const char* what, F32&& f32, F64&& f64) {
  auto run = [&](auto tag, auto&& f) -> py::array {
    using T = decltype(tag);
    CArray<T> in = last_dim<T>(input, InDim, what);
    const std::size_t n = std::size_t(in.size()) / InDim;
    check_vectors(in.data(), n, InDim, direction, what);
    py::array_t<T> out(shape_with_last(in, OutDim));
    T* o = out.mutable_data();
    const T* i = in.data();
    for (std::size_t k = 0; k < n; ++k) f(i + k * InDim, o + k * OutDim);
    return out;
  };
  return is_float32(input, what) ? run(float(), f32) : run(double(), f64);
}

template <typename T>
void uv_of(const T* d, T* uv) {
  const TVec2<T> r = latlong_uv(TVec3<T>(d[0], d[1], d[2]));
  uv[0] = r.x;
  uv[1] = r.y;
}
template <typename T>
void dir_of(const T* uv, T* d) {
  const TVec3<T> r = latlong_dir(TVec2<T>(uv[0], uv[1]));
  d[0] = r.x, d[1] = r.y, d[2] = r.z;
}
template <typename T>
void sphere_st_of(const T* r, T* st) {
  const TVec2<T> v = spheremap_st(TVec3<T>(r[0], r[1], r[2]));
  st[0] = v.x;
  st[1] = v.y;
}
template <typename T>
void sphere_dir_of(const T* st, T* r) {
  const TVec3<T> v = spheremap_dir(TVec2<T>(st[0], st[1]));
  r[0] = v.x, r[1] = v.y, r[2] = v.z;
}

template <typename T>
py::tuple cube_face_uv_impl(const py::array& input) {
  CArray<T> in = last_dim<T>(input, 3, "d");
  const std::size_t n = std::size_t(in.size()) / 3;
  check_vectors(in.data(), n, 3, true, "d");
  py::array_t<std::int32_t> faces(shape_with_last(in, -1));
  py::array_t<T> st(shape_with_last(in, 2));
  const T* d = in.data();
  std::int32_t* f = faces.mutable_data();
  T* o = st.mutable_data();
  for (std::size_t k = 0; k < n; ++k) {
    const CubeCoord<T> cc = cube_face_uv(TVec3<T>(d[3 * k], d[3 * k + 1], d[3 * k + 2]));
    f[k] = cc.face;
    o[2 * k] = cc.st.x;
    o[2 * k + 1] = cc.st.y;
  }
  return py::make_tuple(faces, st);
}

template <typename T>
py::array cube_dir_impl(const py::array& face_in, const py::array& st_in) {
  CArray<T> st = last_dim<T>(st_in, 2, "st");
  const std::size_t n = std::size_t(st.size()) / 2;
  check_vectors(st.data(), n, 2, false, "st");
  auto faces = CArray<std::int32_t>::ensure(face_in);
  if (!faces || std::size_t(faces.size()) != n) {
    throw InvalidArgument(
        concat("face: expected one face index per (s, t) pair (", n, "), got ", faces ? faces.size() : 0));
  }
  py::array_t<T> out(shape_with_last(st, 3));
  const std::int32_t* f = faces.data();
  const T* s = st.data();
  T* o = out.mutable_data();
  for (std::size_t k = 0; k < n; ++k) {
    if (f[k] < 0 || f[k] > 5)
      throw InvalidArgument(concat("face: expected 0..5 (+X -X +Y -Y +Z -Z), got ", f[k], " at index ", k));
    const TVec3<T> d = cube_dir(int(f[k]), TVec2<T>(s[2 * k], s[2 * k + 1]));
    o[3 * k] = d.x, o[3 * k + 1] = d.y, o[3 * k + 2] = d.z;
  }
  return out;
}

// A 3 x 3 rotation from Python (None = identity); rows of the array are rows of the matrix.
Mat3 view_from(const py::object& view) {
  if (view.is_none()) return Mat3(1.0f);
  const Mat3 m = matrix_from_array<Mat3>(view, "view", "a 3 x 3 rotation matrix (eye_from_world) or None");
  check_rotation(m, "view");
  return m;
}

// to_world: None (the identity), a 3 x 3 rotation (world_from_map), or a scene file's transform
// list of rotations, [{"rotate": [degrees, x, y, z]}, ...], composed as there (the first outermost).
Mat3 to_world_from(const py::handle& value) {
  if (value.is_none()) return Mat3(1.0f);
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    const py::sequence steps = py::reinterpret_borrow<py::sequence>(value);
    if (py::len(steps) == 0 || py::isinstance<py::dict>(steps[0])) {
      Mat3 m(1.0f);
      for (std::size_t k = 0; k < py::len(steps); ++k) {
        const py::handle step = steps[k];
        if (!py::isinstance<py::dict>(step) || py::len(step) != 1 || !step.contains("rotate")) {
          throw InvalidArgument(concat("to_world: step ", k, ": expected rotations only, {\"rotate\": [degrees, ",
                                       "x, y, z]} (an environment cannot be translated, scaled or sheared), got ",
                                       std::string(py::repr(step))));
        }
        const py::handle r = step["rotate"];
        std::vector<double> v;
        try {
          v = r.cast<std::vector<double>>();
        } catch (const py::cast_error&) {
        }
        if (v.size() != 4) {
          throw InvalidArgument(concat("to_world: step ", k, ": \"rotate\" expects [degrees, x, y, z], got ",
                                       std::string(py::repr(r))));
        }
        m = m * Mat3(rotate(v[0], Vec3(float(v[1]), float(v[2]), float(v[3]))));
      }
      return m;
    }
  }
  return matrix_from_array<Mat3>(value, "to_world",
                                 "a 3 x 3 rotation matrix (world_from_map), a list of {\"rotate\": "
                                 "[degrees, x, y, z]} steps, or None");
}

// `map` with to_world and scale (the identity and 1 leave it as made: bit-identical lookups).
template <typename Map>
std::shared_ptr<Map> transformed(std::shared_ptr<Map> map, const py::object& to_world, double scale) {
  const Mat3 m = to_world_from(to_world);
  if (m == Mat3(1.0f) && scale == 1.0) return map;
  return std::static_pointer_cast<Map>(map->with_transform(m, float(scale)));
}

py::array read_only(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array sample_map(const EnvironmentMap& map, const py::array& dirs_in, const std::string& filter_name_in,
                     const py::object& lod_in, const py::object& cone_in) {
  const Filter filter = parse_filter(filter_name_in);
  map.check_filter(filter);
  is_float32(dirs_in, "dirs");
  CArray<float> dirs = last_dim<float>(dirs_in, 3, "dirs");
  const std::size_t n = std::size_t(dirs.size()) / 3;
  if (!lod_in.is_none() && !cone_in.is_none())
    throw InvalidArgument("lod and cone_angle: give at most one of them");
  const bool by_cone = !cone_in.is_none();
  const py::object& level_in = by_cone ? cone_in : lod_in;
  const char* level_what = by_cone ? "cone_angle" : "lod";
  CArray<float> levels;  // default-constructed: an empty array, not a null handle
  const bool has_levels = !level_in.is_none();
  if (has_levels) {
    levels = CArray<float>::ensure(level_in);
    if (!levels || (levels.size() != 1 && std::size_t(levels.size()) != n)) {
      throw InvalidArgument(concat(level_what, ": expected a number or one value per direction (", n, ")"));
    }
    check_vectors(levels.data(), std::size_t(levels.size()), 1, false, level_what);
  }
  const int c = map.channels();
  py::array_t<float> out(shape_with_last(dirs, c));
  const float* d = dirs.data();
  const float* lv = has_levels ? levels.data() : nullptr;
  const std::size_t lv_step = has_levels && levels.size() > 1 ? 1 : 0;
  float* o = out.mutable_data();
  // The directions are checked (check_vectors' rule and message) as they are copied, in the
  // parallel loop: a separate scalar pass over them took a third of a large lookup. Lookups of
  // invalid directions read zeros meanwhile; the first invalid one is reported after the loop.
  std::atomic<std::size_t> first_invalid{n};
  {
    py::gil_scoped_release release;
    parallel_for(n, 4096, 0, [&](std::size_t begin, std::size_t end) {
      // Structure of arrays for the batched lookup (environment_map.h), kLookupBatch at a time.
      float x[kLookupBatch], y[kLookupBatch], z[kLookupBatch], lv_batch[kLookupBatch];
      for (std::size_t b = begin; b < end; b += kLookupBatch) {
        const std::size_t m = std::min(kLookupBatch, end - b);
        int invalid = 0;  // an int of bitwise ORs: the copy loop stays branch-free
        for (std::size_t k = 0; k < m; ++k) {
          x[k] = d[3 * (b + k)], y[k] = d[3 * (b + k) + 1], z[k] = d[3 * (b + k) + 2];
          invalid |= !valid_direction(Vec3(x[k], y[k], z[k]));
        }
        if (lv)
          for (std::size_t k = 0; k < m; ++k) lv_batch[k] = lv[(b + k) * lv_step];
        if (invalid) {
          std::size_t k = 0;
          while (valid_direction(Vec3(x[k], y[k], z[k]))) ++k;
          std::size_t seen = first_invalid.load();
          while (b + k < seen && !first_invalid.compare_exchange_weak(seen, b + k)) {
          }
        }
        map.sample_batch(DirectionArrays{x, y, z}, m, filter, by_cone ? LevelBy::Cone : LevelBy::Lod,
                         lv ? lv_batch : nullptr, o + b * std::size_t(c));
      }
    });
  }
  if (const std::size_t k = first_invalid.load(); k < n) check_vectors(d + 3 * k, 1, 3, true, "dirs", k);
  return out;
}

std::string cube_layout_arg(const py::object& layout) {
  return layout.is_none() ? std::string() : py::cast<std::string>(layout);
}

// str or os.PathLike -> path string.
std::string path_arg(const py::object& path) {
  return py::cast<std::string>(py::module_::import("os").attr("fspath")(path));
}


// (k, 3) SH coefficients from Python (float64), k = 1, 4 or 9.
ShCoeffs sh_coeffs_from(const py::array& array) {
  CArray<double> a = CArray<double>::ensure(array);
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw InvalidArgument(concat("coeffs: expected an array of shape (9, 3) (or (1, 3), (4, 3)), got shape ",
                                 std::string(py::str(py::cast(std::vector<py::ssize_t>(
                                     array.shape(), array.shape() + array.ndim()))))));
  }
  ShCoeffs coeffs(std::size_t(a.shape(0)));
  sh_order_of_count(coeffs.size());
  check_vectors(a.data(), coeffs.size(), 3, false, "coeffs");
  for (std::size_t k = 0; k < coeffs.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) coeffs[k][c] = a.data()[k * 3 + c];
  return coeffs;
}

void bind_sh_irradiance(py::module_& m) {
  m.def(
      "sh_irradiance",
      [](const EnvironmentMap& map, int order, int threads) {
        ShCoeffs coeffs;
        {
          py::gil_scoped_release release;
          coeffs = sh_project(map, order, threads);
        }
        py::array_t<double> out({py::ssize_t(coeffs.size()), py::ssize_t(3)});
        for (std::size_t k = 0; k < coeffs.size(); ++k)
          for (std::size_t c = 0; c < 3; ++c) out.mutable_data()[k * 3 + c] = coeffs[k][c];
        return out;
      },
      py::arg("map"), py::arg("order") = 2, py::arg("threads") = 0,
      "((order + 1)^2, 3) real SH coefficients of the map's radiance (sh_irradiance.h).");
  m.def(
      "sh_eval_irradiance",
      [](const py::array& coeffs_in, const py::array& normals, const std::string& window) {
        const ShCoeffs coeffs = sh_coeffs_from(coeffs_in);
        const ShWindow w = kShWindowNames.parse(window);
        CArray<double> in = last_dim<double>(normals, 3, "normals");
        const std::size_t n = std::size_t(in.size()) / 3;
        check_vectors(in.data(), n, 3, true, "normals");
        py::array_t<double> out(shape_with_last(in, 3));
        const double* src = in.data();
        double* dst = out.mutable_data();
        for (std::size_t k = 0; k < n; ++k) {
          const DVec3 d = glm::normalize(DVec3{src[3 * k], src[3 * k + 1], src[3 * k + 2]});
          const std::array<double, 3> e = sh_irradiance_at(coeffs, d, w);
          for (std::size_t c = 0; c < 3; ++c) dst[3 * k + c] = e[c];
        }
        return out;
      },
      py::arg("coeffs"), py::arg("normals"), py::arg("window") = "none",
      "(..., 3) normals -> (..., 3) irradiance E(n) from SH radiance coefficients.");
  m.def(
      "sh_irradiance_cube",
      [](const py::array& coeffs_in, int size, const std::string& window, int threads) {
        const ShCoeffs coeffs = sh_coeffs_from(coeffs_in);
        const ShWindow w = kShWindowNames.parse(window);
        py::gil_scoped_release release;
        return sh_irradiance_cube(coeffs, size, w, threads);
      },
      py::arg("coeffs"), py::arg("size"), py::arg("window") = "none", py::arg("threads") = 0,
      "An RGB CubeMap of face size `size` holding E(n) at each texel's direction.");
}

}  // namespace

void bind_environment(py::module_& m) {
  m.def(
      "latlong_uv",
      [](const py::array& d) { return map_vectors<3, 2>(d, true, "d", uv_of<float>, uv_of<double>); },
      py::arg("d"), "(..., 3) directions -> (..., 2) lat-long (u, v) (mapping.h).");
  m.def(
      "latlong_dir",
      [](const py::array& uv) { return map_vectors<2, 3>(uv, false, "uv", dir_of<float>, dir_of<double>); },
      py::arg("uv"), "(..., 2) lat-long (u, v) -> (..., 3) unit directions.");
  m.def(
      "spheremap_uv",
      [](const py::array& r) {
        return map_vectors<3, 2>(r, true, "r", sphere_st_of<float>, sphere_st_of<double>);
      },
      py::arg("r"), "(..., 3) eye-space reflected directions -> (..., 2) sphere-map (s, t).");
  m.def(
      "spheremap_dir",
      [](const py::array& st) {
        return map_vectors<2, 3>(st, false, "st", sphere_dir_of<float>, sphere_dir_of<double>);
      },
      py::arg("st"), "(..., 2) sphere-map (s, t) -> (..., 3) unit eye-space directions.");
  m.def(
      "cube_face_uv",
      [](const py::array& d) {
        return is_float32(d, "d") ? cube_face_uv_impl<float>(d) : cube_face_uv_impl<double>(d);
      },
      py::arg("d"), "(..., 3) directions -> (face (...) int32, st (..., 2)).");
  m.def(
      "cube_dir",
      [](const py::array& face, const py::array& st) {
        return is_float32(st, "st") ? cube_dir_impl<float>(face, st) : cube_dir_impl<double>(face, st);
      },
      py::arg("face"), py::arg("st"), "face (...) int, st (..., 2) -> (..., 3) unit directions.");
  m.def(
      "detect_layout", [](int w, int h) { return std::string(file_layout_name(detect_layout(w, h))); },
      py::arg("width"), py::arg("height"),
      "The layout an image of this size holds: latlong, cross, vcross or strip.");
  m.def("supersampling_for", &supersampling_for, py::arg("ratio"),
        "Sub-samples per axis a conversion uses for an output texel `ratio` source texels wide.");

  py::class_<EnvironmentMap, std::shared_ptr<EnvironmentMap>> base(
      m, "EnvironmentMap", "An environment map (LatLongMap, CubeMap, SphereMap).");
  // Registered before the base class's methods so their signatures name these Python types.
  py::class_<LatLongMap, EnvironmentMap, std::shared_ptr<LatLongMap>> latlong(m, "LatLongMap");
  py::class_<CubeMap, EnvironmentMap, std::shared_ptr<CubeMap>> cube(m, "CubeMap");
  // The base of the flat projections.
  py::class_<FlatMap, EnvironmentMap, std::shared_ptr<FlatMap>>(
      m, "FlatMap", "A flat-projection map: SphereMap, AngularMap, FisheyeMap or DualFisheyeMap.");
  py::class_<SphereMap, FlatMap, std::shared_ptr<SphereMap>> sphere(m, "SphereMap");
  py::class_<AngularMap, FlatMap, std::shared_ptr<AngularMap>> angular(m, "AngularMap");
  py::class_<FisheyeMap, FlatMap, std::shared_ptr<FisheyeMap>> fisheye(m, "FisheyeMap");
  py::class_<DualFisheyeMap, FlatMap, std::shared_ptr<DualFisheyeMap>> dual_fisheye(m, "DualFisheyeMap");
  base.def_property_readonly("layout", [](const EnvironmentMap& e) { return layout_name(e.layout()); })
      .def_property_readonly("channels", &EnvironmentMap::channels)
      .def_property_readonly("mip_levels", &EnvironmentMap::mip_levels)
      .def_property_readonly("texel_angle", &EnvironmentMap::texel_angle)
      .def("sample", &sample_map, py::arg("dirs"), py::arg("filter") = "bilinear",
           py::arg("lod") = py::none(), py::arg("cone_angle") = py::none(),
           "(..., 3) world directions -> (..., C) float32 radiance. `lod` (a number or one per direction) "
           "picks the mip level; `cone_angle` (radians, full apex angle) picks it from the footprint.")
      .def(
          "to_latlong",
          [](const EnvironmentMap& e, int width, const py::object& progress, int threads) {
            return run_job([&](Progress& p) { return to_latlong(e, width, &p, threads); }, progress);
          },
          py::arg("width"), py::arg("progress") = py::none(), py::arg("threads") = 0)
      .def(
          "to_cube",
          [](const EnvironmentMap& e, int size, const py::object& progress, int threads) {
            return run_job([&](Progress& p) { return to_cube(e, size, &p, threads); }, progress);
          },
          py::arg("size"), py::arg("progress") = py::none(), py::arg("threads") = 0)
      .def(
          "to_sphere",
          [](const EnvironmentMap& e, int size, const py::object& view, const py::object& progress,
             int threads) {
            const Mat3 eye_from_world = view_from(view);
            return run_job([&](Progress& p) { return to_sphere(e, size, eye_from_world, &p, threads); },
                           progress);
          },
          py::arg("size"), py::arg("view") = py::none(), py::arg("progress") = py::none(),
          py::arg("threads") = 0)
      .def_property_readonly(
          "to_world", [](const EnvironmentMap& e) { return array_from_matrix(e.to_world()); },
          "The 3 x 3 rotation world_from_map applied at lookup (float64 copy).")
      .def_property_readonly("scale", &EnvironmentMap::scale, "The intensity scale applied at lookup.")
      .def(
          "transformed",
          [](const EnvironmentMap& e, const py::object& to_world, const py::object& scale) {
            const Mat3 m = to_world.is_none() ? e.to_world() : to_world_from(to_world);
            const float s = scale.is_none() ? e.scale() : scale.cast<float>();
            return e.with_transform(m, s);
          },
          py::arg("to_world") = py::none(), py::arg("scale") = py::none(),
          "A map sharing this one's texels (no copy) with `to_world` and `scale` replacing the present ones "
          "(None keeps each).")
      .def(
          "to_angular",
          [](const EnvironmentMap& e, int size, const py::object& progress, int threads) {
            const FlatProjection projection{Layout::Angular, kPi, Mat3(1.0f)};
            return run_job([&](Progress& p) { return to_flat(e, size, projection, &p, threads); }, progress);
          },
          py::arg("size"), py::arg("progress") = py::none(), py::arg("threads") = 0,
          "A size x size angular map (light probe).")
      .def(
          "to_fisheye",
          [](const EnvironmentMap& e, int size, float fov, const py::object& progress, int threads) {
            const FlatProjection projection{Layout::Fisheye, fov * kPi / 180.0f, Mat3(1.0f)};
            return run_job([&](Progress& p) { return to_flat(e, size, projection, &p, threads); }, progress);
          },
          py::arg("size"), py::arg("fov") = kDefaultFisheyeFovDegrees, py::arg("progress") = py::none(),
          py::arg("threads") = 0, "A size x size equidistant fisheye along +z of field of view `fov` degrees.")
      .def(
          "to_dual_fisheye",
          [](const EnvironmentMap& e, int size, float fov, const py::object& progress, int threads) {
            const FlatProjection projection{Layout::DualFisheye, fov * kPi / 180.0f, Mat3(1.0f)};
            return run_job([&](Progress& p) { return to_flat(e, size, projection, &p, threads); }, progress);
          },
          py::arg("size"), py::arg("fov") = kDefaultDualFisheyeFovDegrees, py::arg("progress") = py::none(),
          py::arg("threads") = 0, "A 2 size x size dual fisheye, each lens of field of view `fov` degrees.")
      .def(
          "save",
          [](const EnvironmentMap& e, const py::object& path_in, const py::object& layout, bool mirror,
             const std::string& convention) {
            const std::string name = cube_layout_arg(layout), path = path_arg(path_in);
            py::gil_scoped_release release;
            save_environment(e, path, name, mirror, convention);
          },
          py::arg("path"), py::arg("layout") = py::none(), py::arg("mirror") = false,
          py::arg("convention") = "opengl",
          "Writes the map to `path` (str or os.PathLike) in `layout` (None: latlong / cross, or faces for a "
          "'{face}' path / the flat map's own kind; also vcross, strip). `mirror` flips each cube face "
          "left-right; `convention` 'py360convert' writes cross and strip as py360convert's dice and horizon "
          "(faces mirrored, F R B L U D).");

  latlong.def(py::init([](const py::array& image, const py::object& to_world, double scale) {
             return transformed(std::make_shared<LatLongMap>(image_from_array(image, "image")), to_world, scale);
           }),
           py::arg("image"), py::arg("to_world") = py::none(), py::arg("scale") = 1.0)
      .def_property_readonly("data",
                             [](py::object self) {
                               return read_only(view_of_image(self.cast<const LatLongMap&>().image(), self));
                             })
      .def_property_readonly(
          "shape", [](const LatLongMap& e) { return py::make_tuple(e.height(), e.width(), e.channels()); });

  cube.def(py::init([](const py::array& faces_in, const py::object& to_world, double scale) {
             if (faces_in.dtype().kind() != 'f') {
               throw InvalidArgument(concat("faces: expected a float32 or float64 array, got dtype ",
                                            std::string(py::str(faces_in.dtype()))));
             }
             if ((faces_in.ndim() != 3 && faces_in.ndim() != 4) || faces_in.shape(0) != 6 ||
                 faces_in.shape(1) != faces_in.shape(2)) {
               throw InvalidArgument(concat("faces: expected shape (6, N, N) or (6, N, N, C), got ",
                                            std::string(py::str(py::cast(std::vector<py::ssize_t>(
                                                faces_in.shape(), faces_in.shape() + faces_in.ndim()))))));
             }
             auto a = CArray<float>::ensure(faces_in);
             const int n = int(a.shape(1)), c = a.ndim() == 4 ? int(a.shape(3)) : 1;
             return transformed(
                 std::make_shared<CubeMap>(n, c, FloatBuffer(a.data(), a.data() + a.size())), to_world,
                 scale);
           }),
           py::arg("faces"), py::arg("to_world") = py::none(), py::arg("scale") = 1.0)
      .def_property_readonly(
          "data",
          [](py::object self) {
            const CubeMap& e = self.cast<const CubeMap&>();
            const py::ssize_t n = e.size(), c = e.channels();
            return read_only(py::array_t<float>({py::ssize_t(6), n, n, c}, e.data(), self));
          })
      .def_property_readonly("size", &CubeMap::size)
      .def_property_readonly(
          "shape", [](const CubeMap& e) { return py::make_tuple(6, e.size(), e.size(), e.channels()); });

  sphere.def(py::init([](const py::array& image, const py::object& view, const py::object& to_world,
                         double scale) {
             return transformed(std::make_shared<SphereMap>(image_from_array(image, "image"), view_from(view)),
                                to_world, scale);
           }),
           py::arg("image"), py::arg("view") = py::none(), py::arg("to_world") = py::none(),
           py::arg("scale") = 1.0)
      .def_property_readonly("data",
                             [](py::object self) {
                               return read_only(view_of_image(self.cast<const SphereMap&>().image(), self));
                             })
      .def_property_readonly("view", [](const SphereMap& e) { return array_from_matrix(e.eye_from_world()); })
      .def_property_readonly("size", &SphereMap::size)
      .def_property_readonly(
          "shape", [](const SphereMap& e) { return py::make_tuple(e.size(), e.size(), e.channels()); });

  auto flat_common = [](auto& cls) {  // repr and _repr_png_: python/envmap/display.py
    using Map = typename std::remove_reference_t<decltype(cls)>::type;
    cls.def_property_readonly("data",
                              [](py::object self) {
                                return read_only(view_of_image(self.cast<const Map&>().image(), self));
                              })
        .def_property_readonly("size", &Map::size)
        .def_property_readonly("shape", [](const Map& e) {
          return py::make_tuple(e.image().height(), e.image().width(), e.channels());
        });
  };
  angular.def(py::init([](const py::array& image) {
    return std::make_shared<AngularMap>(image_from_array(image, "image"));
  }),
              py::arg("image"));
  flat_common(angular);
  fisheye
      .def(py::init([](const py::array& image, float fov) {
             return std::make_shared<FisheyeMap>(image_from_array(image, "image"), fov * kPi / 180.0f);
           }),
           py::arg("image"), py::arg("fov") = kDefaultFisheyeFovDegrees)
      .def_property_readonly("fov", [](const FisheyeMap& e) { return e.fov() * 180.0f / kPi; });
  flat_common(fisheye);
  dual_fisheye
      .def(py::init([](const py::array& image, float fov) {
             return std::make_shared<DualFisheyeMap>(image_from_array(image, "image"), fov * kPi / 180.0f);
           }),
           py::arg("image"), py::arg("fov") = kDefaultDualFisheyeFovDegrees)
      .def_property_readonly("fov", [](const DualFisheyeMap& e) { return e.fov() * 180.0f / kPi; });
  flat_common(dual_fisheye);

  m.def(
      "load_environment",
      [](const std::string& path, const std::string& layout, bool mirror, const py::object& view, float fov,
         const std::string& convention) {
        const Mat3 eye_from_world = view_from(view);
        py::gil_scoped_release release;
        return load_environment(path, layout, mirror, eye_from_world, fov, convention);
      },
      py::arg("path"), py::arg("layout") = "auto", py::arg("mirror") = false, py::arg("view") = py::none(),
      py::arg("fov") = 0.0f, py::arg("convention") = "opengl");
  bind_sh_irradiance(m);
}

}  // namespace envmap::bindings
