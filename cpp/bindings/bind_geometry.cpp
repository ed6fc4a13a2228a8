// Bindings of cpp/envmap/geometry/ and core/transform.h, and a testing/benchmark hook into
// cpp/envmap/accel/ (intersect). Meshes cross as (vertices, indices, normals, uvs) arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "envmap/accel/embree_scene.h"
#include "envmap/core/parallel.h"
#include "envmap/core/transform.h"
#include "envmap/geometry/mesh_io.h"
#include "envmap/geometry/shapes.h"
#include "envmap/geometry/teapot.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

// Closest hits of rays against one mesh and/or spheres, through EmbreeScene::intersect_many on
// parallel chunks of 256 rays (deterministic). Misses: t = inf, ids = -1.
py::tuple intersect(const py::handle& vertices, const py::handle& indices, const py::array& origins,
                    const py::array& directions, const py::handle& spheres, float t_min, float t_max,
                    int threads, bool timing) {
  EmbreeScene scene;
  if (!vertices.is_none())
    scene.add_mesh(mesh_from_arrays(vertices, indices, py::none(), py::none(), "intersect: mesh"));
  if (!spheres.is_none()) {
    auto s = CArray<double>::ensure(spheres);
    if (!s || s.ndim() != 2 || s.shape(1) != 4)
      throw InvalidArgument("intersect: spheres must have shape (n, 4): center x, y, z, radius");
    for (py::ssize_t i = 0; i < s.shape(0); ++i)
      scene.add_sphere(Vec3(s.at(i, 0), s.at(i, 1), s.at(i, 2)), float(s.at(i, 3)));
  }
  if (scene.geometry_count() == 0)
    throw InvalidArgument("intersect: give a mesh (vertices, indices) or spheres");
  scene.commit();
  const auto o = vec3_array<float>(origins, "origins");
  const auto d = vec3_array<float>(directions, "directions");
  if (o.size() != d.size())
    throw InvalidArgument(
        concat("intersect: origins and directions differ in size: ", o.size() / 3, " vs ", d.size() / 3));
  const std::size_t n = std::size_t(o.size() / 3);
  std::vector<Ray> rays(n);
  for (std::size_t k = 0; k < n; ++k) {
    rays[k] = Ray{vec3_at(o.data(), k), vec3_at(d.data(), k), t_min, t_max};
  }
  std::vector<std::optional<Hit>> hits(n);
  double seconds = 0.0;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    parallel_for(n, 256, threads, [&](std::size_t begin, std::size_t end) {
      scene.intersect_many(rays.data() + begin, hits.data() + begin, end - begin);
    });
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const auto shape = shape_with_last(origins, -1);
  py::array_t<float> t(shape);
  py::array_t<std::int64_t> prim(shape), geom(shape);
  for (std::size_t k = 0; k < n; ++k) {
    t.mutable_data()[k] = hits[k] ? hits[k]->t : std::numeric_limits<float>::infinity();
    prim.mutable_data()[k] = hits[k] ? std::int64_t(hits[k]->primitive_id) : -1;
    geom.mutable_data()[k] = hits[k] ? std::int64_t(hits[k]->geometry_id) : -1;
  }
  if (timing) return py::make_tuple(t, prim, geom, seconds);
  return py::make_tuple(t, prim, geom);
}

}  // namespace

void bind_geometry(py::module_& m) {
  m.def(
      "translate", [](const py::handle& v) { return array_from_matrix(translate(dvec3(v, "translate: v"))); },
      py::arg("v"), "glTranslate(v) as a 4x4 float64 matrix acting on column vectors.");
  m.def(
      "rotate",
      [](double angle, const py::handle& axis) {
        return array_from_matrix(rotate(angle, dvec3(axis, "rotate: axis")));
      },
      py::arg("angle_degrees"), py::arg("axis"), "glRotate(angle_degrees, axis) as a 4x4 float64 matrix.");
  m.def(
      "scale", [](const py::handle& v) { return array_from_matrix(scale(dvec3(v, "scale: v"))); }, py::arg("v"),
      "glScale(v) as a 4x4 float64 matrix.");

  m.def(
      "teapot", [](int level) { return arrays_from_mesh(make_teapot(level)); }, py::arg("level") = 10,
      "The Utah teapot, y up: (vertices, indices, normals, uvs).");
  m.def(
      "teapot_triangle_patches",
      [](int level) {
        std::vector<std::uint8_t> patches;
        make_teapot(level, &patches);
        py::array_t<std::uint8_t> out(py::ssize_t(patches.size()));
        std::copy(patches.begin(), patches.end(), out.mutable_data());
        return out;
      },
      py::arg("level") = 10, "Patch index (0..31) of each triangle of teapot(level).");
  m.def(
      "teapot_data",
      [] {
        py::array_t<float> points({py::ssize_t(kTeapotControlPointCount), py::ssize_t(3)});
        for (int i = 0; i < kTeapotControlPointCount; ++i)
          for (int k = 0; k < 3; ++k) points.mutable_at(i, k) = teapot_control_points()[i][k];
        py::array_t<std::int32_t> patches({py::ssize_t(kTeapotPatchCount), py::ssize_t(16)});
        for (int p = 0; p < kTeapotPatchCount; ++p)
          for (int k = 0; k < 16; ++k) patches.mutable_at(p, k) = teapot_patches()[p][k];
        return py::make_tuple(points, patches);
      },
      "Newell's data, z up: (control points (306, 3), patches (32, 16) zero-based).");
  m.def(
      "uv_sphere", [](float r, int s, int rings) { return arrays_from_mesh(make_uv_sphere(r, s, rings)); },
      py::arg("radius") = 1.0f, py::arg("segments") = 64, py::arg("rings") = 32);
  m.def(
      "torus", [](float R, float r, int a, int b) { return arrays_from_mesh(make_torus(R, r, a, b)); },
      py::arg("major_radius") = 1.0f, py::arg("minor_radius") = 0.25f, py::arg("major_segments") = 64,
      py::arg("minor_segments") = 32);
  m.def(
      "box",
      [](const py::handle& lo, const py::handle& hi) {
        return arrays_from_mesh(make_box(vec3(lo, "box: min"), vec3(hi, "box: max")));
      },
      py::arg("min"), py::arg("max"));
  m.def(
      "plane",
      [](const py::handle& c, const py::handle& n, double w, double h, int div) {
        return arrays_from_mesh(
            make_plane(vec3(c, "plane: center"), vec3(n, "plane: normal"), Vec2(w, h), div));
      },
      py::arg("center"), py::arg("normal"), py::arg("width"), py::arg("height"), py::arg("divisions") = 1);
  m.def(
      "load_mesh",
      [](const std::string& path) {
        Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = load_mesh(path);
        }
        return arrays_from_mesh(mesh);
      },
      py::arg("path"), "Reads OBJ/PLY/STL/glTF: (vertices, indices, normals, uvs or None).");
  m.def(
      "vertex_normals",
      [](const py::handle& vertices, const py::handle& indices) {
        return table<float>(compute_vertex_normals(mesh_from_arrays(vertices, indices, py::none(), py::none(),
                                                                    "vertex_normals")),
                            3);
      },
      py::arg("vertices"), py::arg("indices"), "Area-weighted unit vertex normals (N, 3) float32.");

  m.def("intersect", &intersect, py::arg("vertices"), py::arg("indices"), py::arg("origins"),
        py::arg("directions"), py::kw_only(), py::arg("spheres") = py::none(), py::arg("t_min") = 0.0f,
        py::arg("t_max") = std::numeric_limits<float>::infinity(), py::arg("threads") = 0,
        py::arg("timing") = false,
        "Testing/benchmark hook: closest hits of rays (origins, directions (..., 3)) against one mesh "
        "(vertices, indices; or None) and spheres ((n, 4): center, radius; geometry ids after the mesh) "
        "through EmbreeScene. Returns (t float32, prim_id int64, geom_id int64), shape (...); "
        "misses have t = inf and ids -1. With timing=True a 4th element gives the seconds spent "
        "intersecting alone (no scene build, no array conversion): the core's intersection ceiling.");
}

}  // namespace envmap::bindings
