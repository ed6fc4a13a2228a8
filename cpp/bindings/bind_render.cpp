// Bindings of cpp/envmap/render/: materials, Light, Camera, Scene (the C++ side of
// envmap.Scene in python/envmap/scene.py) and render().
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "render_options_args.h"
#include "envmap/core/error.h"
#include "envmap/render/render.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

// Exactly n finite numbers from any sequence or array; InvalidArgument naming `what` otherwise.
std::vector<double> numbers(const py::handle& value, std::size_t n, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || std::size_t(a.size()) != n || a.ndim() != 1) {
    throw InvalidArgument(concat(what, ": expected ", n, " numbers, got ", std::string(py::repr(value))));
  }
  std::vector<double> out(a.data(), a.data() + n);
  for (double v : out) {
    if (!std::isfinite(v))
      throw InvalidArgument(concat(what, ": expected finite numbers, got ", std::string(py::repr(value))));
  }
  return out;
}

Vec3 vec3(const py::handle& value, const char* what) {
  const auto v = numbers(value, 3, what);
  return Vec3(float(v[0]), float(v[1]), float(v[2]));
}
Vec2 vec2(const py::handle& value, const char* what) {
  const auto v = numbers(value, 2, what);
  return Vec2(float(v[0]), float(v[1]));
}
py::tuple tuple3(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

// A colour: three numbers, or one number for grey.
Color color(const py::handle& value, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (a && a.ndim() == 0) return Color(float(*a.data()));  // any scalar (validate() rejects NaN)
  return vec3(value, what);
}

// None -> identity; a 4x4 array (row-major like numpy, acting on column vectors) -> Mat4.
Mat4 transform(const py::object& value) {
  if (value.is_none()) return Mat4(1.0f);
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw InvalidArgument(
        concat("transform: expected a 4x4 matrix or None, got ", std::string(py::repr(value))));
  }
  Mat4 m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m[c][r] = float(a.at(r, c));
  }
  return m;
}

py::array matrix_array(const Mat4& m) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = m[c][r];
  }
  return a;
}

std::shared_ptr<const Image> texture(const py::object& value) {
  if (value.is_none()) return nullptr;
  return std::make_shared<const Image>(image_from_array(value.cast<py::array>(), "Phong texture"));
}

Mesh mesh_from_arrays(const py::array& vertices, const py::array& indices, const py::object& normals,
                      const py::object& uvs) {
  Mesh mesh;
  auto v = vec3_array<float>(vertices, "vertices");
  if (v.ndim() != 2) throw InvalidArgument("vertices: expected an array of shape (N, 3)");
  const float* pv = v.data();
  for (py::ssize_t k = 0; k < v.shape(0); ++k)
    mesh.positions.emplace_back(pv[3 * k], pv[3 * k + 1], pv[3 * k + 2]);
  if (indices.ndim() != 2 || indices.shape(1) != 3 || indices.dtype().kind() == 'f') {
    throw InvalidArgument("indices: expected an integer array of shape (M, 3)");
  }
  auto t = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(indices);
  const long long* pt = t.data();
  for (py::ssize_t k = 0; k < 3 * t.shape(0); ++k) {
    if (pt[k] < 0 || pt[k] >= (long long)mesh.positions.size()) {
      throw InvalidArgument(concat("indices: index ", pt[k], " at position ", k, " is out of range [0, ",
                                   mesh.positions.size(), ")"));
    }
  }
  for (py::ssize_t k = 0; k < t.shape(0); ++k)
    mesh.triangles.emplace_back(pt[3 * k], pt[3 * k + 1], pt[3 * k + 2]);
  if (!normals.is_none()) {
    auto n = vec3_array<float>(normals.cast<py::array>(), "normals");
    if (n.ndim() != 2 || n.shape(0) != v.shape(0))
      throw InvalidArgument("normals: expected one (x, y, z) per vertex");
    const float* pn = n.data();
    for (py::ssize_t k = 0; k < n.shape(0); ++k) {
      const Vec3 normal(pn[3 * k], pn[3 * k + 1], pn[3 * k + 2]);
      const float length = glm::length(normal);
      if (!(length > 0.0f) || !std::isfinite(length)) {
        throw InvalidArgument(concat("normals: normal ", k, " must be finite and non-zero"));
      }
      mesh.normals.push_back(normal / length);
    }
  }
  if (!uvs.is_none()) {
    auto u = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(uvs);
    if (!u || u.ndim() != 2 || u.shape(1) != 2 || u.shape(0) != v.shape(0)) {
      throw InvalidArgument("uvs: expected an array of shape (N, 2), one (u, v) per vertex");
    }
    for (py::ssize_t k = 0; k < u.shape(0); ++k) mesh.uvs.emplace_back(u.at(k, 0), u.at(k, 1));
  }
  validate(mesh, "mesh");
  return mesh;
}

void bind_materials(py::module_& m) {
  py::class_<Mirror>(m, "Mirror", "A perfect mirror: tint * L_env(reflect(d, n)).")
      .def(py::init([](const py::object& tint) {
             Mirror mirror{color(tint, "Mirror tint")};
             validate(Material(mirror), "Mirror");
             return mirror;
           }),
           py::arg("tint") = py::make_tuple(1.0, 1.0, 1.0))
      .def_property_readonly("tint", [](const Mirror& x) { return tuple3(x.tint); })
      .def("__repr__", [](const Mirror& x) {
        return concat("Mirror(tint=(", x.tint.r, ", ", x.tint.g, ", ", x.tint.b, "))");
      });

  py::class_<Glass>(m, "Glass",
                    "A dielectric of index of refraction ior (> 0) in vacuum; tint multiplies transmission.")
      .def(py::init([](double ior, const py::object& tint, const py::object& absorption) {
             Glass glass{float(ior), color(tint, "Glass tint"), color(absorption, "Glass absorption")};
             validate(Material(glass), "Glass");
             return glass;
           }),
           py::arg("ior") = 1.5, py::arg("tint") = py::make_tuple(1.0, 1.0, 1.0),
           py::arg("absorption") = py::make_tuple(0.0, 0.0, 0.0))
      .def_property_readonly("ior", [](const Glass& x) { return x.ior; })
      .def_property_readonly("tint", [](const Glass& x) { return tuple3(x.tint); })
      .def_property_readonly("absorption", [](const Glass& x) { return tuple3(x.absorption); })
      .def("__repr__", [](const Glass& x) {
        return concat("Glass(ior=", x.ior, ", tint=(", x.tint.r, ", ", x.tint.g, ", ", x.tint.b, "))");
      });

  py::class_<Phong>(m, "Phong",
                    "OpenGL fixed-function material, optionally textured (see material/material.h).")
      .def(py::init([](const py::object& c, const py::object& specular, double shininess,
                       const py::object& tex, const std::string& mapping, const std::string& texenv,
                       const py::object& texgen, const py::object& blend_color) {
             Phong phong;
             phong.color = color(c, "Phong color");
             phong.specular = color(specular, "Phong specular");
             phong.shininess = float(shininess);
             phong.texture = texture(tex);
             phong.mapping = parse_surface_mapping(mapping);
             phong.texenv = parse_tex_env(texenv);
             phong.texgen = texgen.is_none() ? TexGen::None : parse_tex_gen(texgen.cast<std::string>());
             phong.blend_color = color(blend_color, "Phong blend_color");
             validate(Material(phong), "Phong");
             return phong;
           }),
           py::arg("color") = py::make_tuple(0.8, 0.8, 0.8),
           py::arg("specular") = py::make_tuple(0.0, 0.0, 0.0), py::arg("shininess") = 32.0,
           py::arg("texture") = py::none(), py::arg("mapping") = "uv", py::arg("texenv") = "modulate",
           py::arg("texgen") = py::none(), py::arg("blend_color") = py::make_tuple(0.0, 0.0, 0.0))
      .def_property_readonly("color", [](const Phong& x) { return tuple3(x.color); })
      .def_property_readonly("specular", [](const Phong& x) { return tuple3(x.specular); })
      .def_property_readonly("shininess", [](const Phong& x) { return x.shininess; })
      .def_property_readonly("texture",
                             [](py::object self) -> py::object {
                               const Phong& x = self.cast<const Phong&>();
                               if (!x.texture) return py::none();
                               return view_of_image(*x.texture, self);
                             })
      .def_property_readonly("mapping", [](const Phong& x) { return surface_mapping_name(x.mapping); })
      .def_property_readonly("texenv", [](const Phong& x) { return tex_env_name(x.texenv); })
      .def_property_readonly("texgen",
                             [](const Phong& x) -> py::object {
                               if (x.texgen == TexGen::None) return py::none();
                               return py::str(tex_gen_name(x.texgen));
                             })
      .def_property_readonly("blend_color", [](const Phong& x) { return tuple3(x.blend_color); })
      .def("__repr__", [](const Phong& x) {
        return concat("Phong(color=(", x.color.r, ", ", x.color.g, ", ", x.color.b,
                      "), shininess=", x.shininess, ", texture=", x.texture ? "<image>" : "None",
                      ", texenv='", tex_env_name(x.texenv), "', texgen='", tex_gen_name(x.texgen), "')");
      });

  py::class_<Diffuse>(m, "Diffuse", "Lambertian reflectance lit by the scene's light.")
      .def(py::init([](const py::object& c) {
             Diffuse d{color(c, "Diffuse color")};
             validate(Material(d), "Diffuse");
             return d;
           }),
           py::arg("color") = py::make_tuple(0.8, 0.8, 0.8))
      .def_property_readonly("color", [](const Diffuse& x) { return tuple3(x.color); })
      .def("__repr__", [](const Diffuse& x) {
        return concat("Diffuse(color=(", x.color.r, ", ", x.color.g, ", ", x.color.b, "))");
      });

  py::class_<Emissive>(m, "Emissive", "Constant radiance.")
      .def(py::init([](const py::object& c) {
             Emissive e{color(c, "Emissive color")};
             validate(Material(e), "Emissive");
             return e;
           }),
           py::arg("color") = py::make_tuple(1.0, 1.0, 1.0))
      .def_property_readonly("color", [](const Emissive& x) { return tuple3(x.color); })
      .def("__repr__", [](const Emissive& x) {
        return concat("Emissive(color=(", x.color.r, ", ", x.color.g, ", ", x.color.b, "))");
      });

  py::class_<Light>(m, "Light", "One positional light like GL_LIGHT0, in world space.")
      .def(py::init([](const py::object& position, const py::object& ambient, const py::object& diffuse,
                       const py::object& specular) {
             Light light{vec3(position, "Light position"), color(ambient, "Light ambient"),
                         color(diffuse, "Light diffuse"), color(specular, "Light specular")};
             validate(light, "Light");
             return light;
           }),
           py::arg("position") = py::make_tuple(5.0, 5.0, 5.0),
           py::arg("ambient") = py::make_tuple(0.2, 0.2, 0.2),
           py::arg("diffuse") = py::make_tuple(1.0, 1.0, 1.0),
           py::arg("specular") = py::make_tuple(1.0, 1.0, 1.0))
      .def_property_readonly("position", [](const Light& x) { return tuple3(x.position); })
      .def_property_readonly("ambient", [](const Light& x) { return tuple3(x.ambient); })
      .def_property_readonly("diffuse", [](const Light& x) { return tuple3(x.diffuse); })
      .def_property_readonly("specular", [](const Light& x) { return tuple3(x.specular); });
}

void bind_camera(py::module_& m) {
  py::class_<Camera>(m, "Camera", "A pinhole camera like gluLookAt + gluPerspective (scene/camera.h).")
      .def_static(
          "look_at",
          [](const py::object& eye, const py::object& target, const py::object& up, double fov_y, int width,
             int height) {
            return Camera::look_at(vec3(eye, "eye"), vec3(target, "target"), vec3(up, "up"), float(fov_y),
                                   width, height);
          },
          py::arg("eye"), py::arg("target"), py::arg("up") = py::make_tuple(0.0, 1.0, 0.0),
          py::arg("fov_y") = 45.0, py::arg("width") = 512, py::arg("height") = 512,
          "fov_y: full vertical angle in degrees, in (0, 180); width, height in pixels.")
      .def_property_readonly("width", &Camera::width)
      .def_property_readonly("height", &Camera::height)
      .def_property_readonly("fov_y", &Camera::fov_y_degrees)
      .def_property_readonly("eye", [](const Camera& c) { return tuple3(c.eye()); })
      .def_property_readonly("target", [](const Camera& c) { return tuple3(c.target()); })
      .def_property_readonly("up", [](const Camera& c) { return tuple3(c.up()); })
      .def_property_readonly("right", [](const Camera& c) { return tuple3(c.right()); })
      .def_property_readonly("true_up", [](const Camera& c) { return tuple3(c.true_up()); })
      .def_property_readonly("back", [](const Camera& c) { return tuple3(c.back()); })
      .def_property_readonly("eye_from_world",
                             [](const Camera& c) { return matrix_array(c.eye_from_world()); })
      .def_property_readonly("pixel_spread_angle", &Camera::pixel_spread_angle)
      .def("__repr__", [](const Camera& c) {
        return concat("Camera(eye=(", c.eye().x, ", ", c.eye().y, ", ", c.eye().z, "), target=(",
                      c.target().x, ", ", c.target().y, ", ", c.target().z, "), fov_y=", c.fov_y_degrees(),
                      ", width=", c.width(), ", height=", c.height(), ")");
      });
}

void bind_scene(py::module_& m) {
  auto role = [](const std::string& name) { return parse_role(name); };
  py::class_<Scene>(m, "Scene", "Objects, a light and an environment map (scene/scene.h).")
      .def(
          py::init([](std::shared_ptr<EnvironmentMap> environment) { return Scene(std::move(environment)); }),
          py::arg("environment"))
      .def(
          "add_sphere",
          [role](Scene& s, const py::object& center, double radius, const Material& material,
                 const std::string& r, const py::object& t) {
            return s.add_sphere(vec3(center, "center"), float(radius), material, role(r), transform(t));
          },
          py::arg("center"), py::arg("radius"), py::arg("material"), py::arg("role") = "object",
          py::arg("transform") = py::none())
      .def(
          "add_mesh",
          [role](Scene& s, const py::array& vertices, const py::array& indices, const Material& material,
                 const py::object& normals, const py::object& uvs, const std::string& r,
                 const py::object& t) {
            return s.add_mesh(mesh_from_arrays(vertices, indices, normals, uvs), material, role(r),
                              transform(t));
          },
          py::arg("vertices"), py::arg("indices"), py::arg("material"), py::arg("normals") = py::none(),
          py::arg("uvs") = py::none(), py::arg("role") = "object", py::arg("transform") = py::none())
      .def(
          "add_mesh_file",
          [role](Scene& s, const std::string& path, const Material& material, const std::string& r,
                 const py::object& t) { return s.add_mesh_file(path, material, role(r), transform(t)); },
          py::arg("path"), py::arg("material"), py::arg("role") = "object", py::arg("transform") = py::none())
      .def(
          "add_torus",
          [role](Scene& s, double major, double minor, const Material& material, const std::string& r,
                 const py::object& t) {
            return s.add_torus(float(major), float(minor), material, role(r), transform(t));
          },
          py::arg("major_radius"), py::arg("minor_radius"), py::arg("material"), py::arg("role") = "object",
          py::arg("transform") = py::none())
      .def(
          "add_box",
          [role](Scene& s, const py::object& lo, const py::object& hi, const Material& material,
                 const std::string& r, const py::object& t) {
            return s.add_box(vec3(lo, "min"), vec3(hi, "max"), material, role(r), transform(t));
          },
          py::arg("min"), py::arg("max"), py::arg("material"), py::arg("role") = "object",
          py::arg("transform") = py::none())
      .def(
          "add_plane",
          [role](Scene& s, const py::object& size, int divisions, const Material& material,
                 const std::string& r, const py::object& t) {
            return s.add_plane(vec2(size, "size"), divisions, material, role(r), transform(t));
          },
          py::arg("size"), py::arg("divisions"), py::arg("material"), py::arg("role") = "object",
          py::arg("transform") = py::none())
      .def(
          "add_teapot",
          [role](Scene& s, int level, const Material& material, const std::string& r, const py::object& t) {
            return s.add_teapot(level, material, role(r), transform(t));
          },
          py::arg("level"), py::arg("material"), py::arg("role") = "object",
          py::arg("transform") = py::none())
      .def("__len__", [](const Scene& s) { return s.objects().size(); })
      .def(
          "material", [](const Scene& s, std::uint32_t id) { return s.object(id).material; }, py::arg("id"))
      .def("set_material", &Scene::set_material, py::arg("id"), py::arg("material"))
      .def(
          "role", [](const Scene& s, std::uint32_t id) { return role_name(s.object(id).role); },
          py::arg("id"))
      .def(
          "kind", [](const Scene& s, std::uint32_t id) { return source_kind(s.object(id).source); },
          py::arg("id"))
      .def(
          "transform",
          [](const Scene& s, std::uint32_t id) { return matrix_array(s.object(id).world_from_object); },
          py::arg("id"))
      .def_property("light", &Scene::light, &Scene::set_light)
      .def_property(
          "environment",
          [](const Scene& s) { return std::const_pointer_cast<EnvironmentMap>(s.environment()); },
          [](Scene& s, std::shared_ptr<EnvironmentMap> environment) {
            s.set_environment(std::move(environment));
          });
}

void bind_render_function(py::module_& m) {
  m.def(
      "render",
      [](const Scene& scene, const Camera& camera, const std::string& mode, const std::string& filter,
         int spp, int threads, const std::vector<std::string>& aovs, const py::object& progress,
         int max_depth, std::shared_ptr<Probe> probe) {
        RenderOptions options = render_options(mode, filter, spp, threads, max_depth, aovs);
        options.probe = std::move(probe);
        validate(options);
        if (scene.objects().empty()) throw InvalidArgument("the scene has no objects to render");
        // Taken with the GIL held, so no Python thread can change the scene once the job runs.
        const Scene::InUse in_use(scene);
        RenderResult result =
            run_job([&](Progress& p) { return render(scene, camera, options, &p); }, progress);
        py::dict arrays;
        for (int a = 0; a < kAovCount; ++a) {
          if (!options.aovs.contains(Aov(a))) continue;
          py::array array = array_from_image(std::move(result.aovs[std::size_t(a)]));
          if (aov_channels(Aov(a)) == 1) array = array.attr("reshape")(camera.height(), camera.width());
          arrays[aov_name(Aov(a))] = array;
        }
        return py::make_tuple(array_from_image(std::move(result.image)), arrays);
      },
      py::arg("scene"), py::arg("camera"), py::arg("mode") = "envmap", py::arg("filter") = "bilinear",
      py::arg("spp") = 1, py::arg("threads") = 0, py::arg("aovs") = std::vector<std::string>{},
      py::arg("progress") = py::none(), py::arg("max_depth") = 8, py::arg("probe") = py::none(),
      "Renders; returns (image H x W x 3 float32, {aov name: array}). The GIL is released while it runs.");
}

}  // namespace

void bind_render(py::module_& m) {
  bind_materials(m);
  bind_camera(m);
  bind_scene(m);
  bind_render_function(m);
}

}  // namespace envmap::bindings
