// Bindings of cpp/envmap/render/: materials, Light, Camera, Scene (the C++ side of
// envmap.Scene in python/envmap/scene.py) and render().
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "render_options_args.h"
#include "envmap/core/error.h"
#include "envmap/render/overrides.h"
#include "envmap/render/render.h"
#include "job.h"
#include "numpy_convert.h"

namespace py = pybind11;

namespace envmap::bindings {
namespace {

// A colour: three numbers, or one number for grey.
Color color(const py::handle& value, const char* what) {
  const auto a = CArray<double>::ensure(value);
  if (a && a.ndim() == 0) return Color(float(*a.data()));  // any scalar (validate() rejects NaN)
  return vec3(value, what);
}

// None -> identity; a 4x4 array (row-major like numpy, acting on column vectors) -> Mat4.
Mat4 transform(const py::object& value) {
  if (value.is_none()) return Mat4(1.0f);
  return matrix_from_array<Mat4>(value, "transform", "a 4x4 matrix or None");
}

std::shared_ptr<const Image> texture(const py::object& value) {
  if (value.is_none()) return nullptr;
  return std::make_shared<const Image>(image_from_array(value.cast<py::array>(), "Phong texture"));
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

  py::class_<RoughMirror>(m, "RoughMirror",
                          "A rough conductor: GGX microfacets of roughness alpha (GGX alpha; 0 = Mirror), "
                          "Fresnel 1, or the conductor Fresnel of the complex index eta + i k (RGB).")
      .def(py::init([](double alpha, const py::object& tint, const py::object& eta, const py::object& k) {
             RoughMirror r;
             r.alpha = float(alpha);
             r.tint = color(tint, "RoughMirror tint");
             if (!k.is_none() && eta.is_none()) throw InvalidArgument("RoughMirror.k needs eta too (eta + i k)");
             if (!eta.is_none()) {
               r.conductor_fresnel = true;
               r.eta = color(eta, "RoughMirror eta");
               if (!k.is_none()) r.k = color(k, "RoughMirror k");
             }
             validate(Material(r), "RoughMirror");
             return r;
           }),
           py::arg("alpha"), py::arg("tint") = py::make_tuple(1.0, 1.0, 1.0), py::arg("eta") = py::none(),
           py::arg("k") = py::none())
      .def_property_readonly("alpha", [](const RoughMirror& x) { return x.alpha; })
      .def_property_readonly("tint", [](const RoughMirror& x) { return tuple3(x.tint); })
      .def_property_readonly("eta",
                             [](const RoughMirror& x) -> py::object {
                               return x.conductor_fresnel ? py::object(tuple3(x.eta)) : py::object(py::none());
                             })
      .def_property_readonly("k",
                             [](const RoughMirror& x) -> py::object {
                               return x.conductor_fresnel ? py::object(tuple3(x.k)) : py::object(py::none());
                             })
      .def("__repr__", [](const RoughMirror& x) {
        std::string fresnel;
        if (x.conductor_fresnel) {
          fresnel = concat(", eta=(", x.eta.r, ", ", x.eta.g, ", ", x.eta.b, "), k=(", x.k.r, ", ", x.k.g, ", ",
                           x.k.b, ")");
        }
        return concat("RoughMirror(alpha=", x.alpha, ", tint=(", x.tint.r, ", ", x.tint.g, ", ", x.tint.b, ")",
                      fresnel, ")");
      });

  py::class_<RoughGlass>(m, "RoughGlass",
                         "A rough dielectric (Walter et al. 2007, GGX alpha; 0 = Glass) of index ior in vacuum.")
      .def(py::init([](double ior, double alpha, const py::object& tint) {
             RoughGlass g{float(ior), float(alpha), color(tint, "RoughGlass tint")};
             validate(Material(g), "RoughGlass");
             return g;
           }),
           py::arg("ior"), py::arg("alpha"), py::arg("tint") = py::make_tuple(1.0, 1.0, 1.0))
      .def_property_readonly("ior", [](const RoughGlass& x) { return x.ior; })
      .def_property_readonly("alpha", [](const RoughGlass& x) { return x.alpha; })
      .def_property_readonly("tint", [](const RoughGlass& x) { return tuple3(x.tint); })
      .def("__repr__", [](const RoughGlass& x) {
        return concat("RoughGlass(ior=", x.ior, ", alpha=", x.alpha, ", tint=(", x.tint.r, ", ", x.tint.g, ", ",
                      x.tint.b, "))");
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
                             [](const Camera& c) { return array_from_matrix(c.eye_from_world()); })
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
                 const py::object& t, float crease_angle) {
            return s.add_mesh(mesh_from_arrays(vertices, indices, normals, uvs), material, role(r),
                              transform(t), crease_angle);
          },
          py::arg("vertices"), py::arg("indices"), py::arg("material"), py::arg("normals") = py::none(),
          py::arg("uvs") = py::none(), py::arg("role") = "object", py::arg("transform") = py::none(),
          py::arg("crease_angle") = kDefaultCreaseAngle)
      .def(
          "add_mesh_file",
          [role](Scene& s, const std::string& path, const Material& material, const std::string& r,
                 const py::object& t, float crease_angle) {
            return s.add_mesh_file(path, material, role(r), transform(t), crease_angle);
          },
          py::arg("path"), py::arg("material"), py::arg("role") = "object", py::arg("transform") = py::none(),
          py::arg("crease_angle") = kDefaultCreaseAngle)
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
          [](const Scene& s, std::uint32_t id) { return array_from_matrix(s.object(id).world_from_object); },
          py::arg("id"))
      .def(
          "world_mesh", [](const Scene& s, std::uint32_t id) { return arrays_from_mesh(s.object(id).mesh); },
          py::arg("id"),
          "(vertices, indices, normals, uvs) of object id in world space, as the renderers intersect "
          "them (a sphere: its fixed-function tessellation).")
      .def(
          "sphere",
          [](const Scene& s, std::uint32_t id) -> py::object {
            const SceneObject& object = s.object(id);
            if (!object.is_sphere) return py::none();
            return py::make_tuple(tuple3(object.center), object.radius);
          },
          py::arg("id"), "(world-space centre, radius) of sphere id; None for other objects.")
      .def_property("light", &Scene::light, &Scene::set_light)
      .def_property(
          "environment",
          [](const Scene& s) { return std::const_pointer_cast<EnvironmentMap>(s.environment()); },
          [](Scene& s, std::shared_ptr<EnvironmentMap> environment) {
            s.set_environment(std::move(environment));
          });
}

py::object probe_object(const std::shared_ptr<const Probe>& probe) {
  if (!probe) return py::none();
  return py::module_::import("envmap.probe").attr("Probe").attr("_from_core")(std::const_pointer_cast<Probe>(probe));
}

std::string options_repr(const RenderOptions& o) {
  std::string aovs;
  for (const std::string& name : aov_names(o.aovs)) aovs += concat(aovs.empty() ? "" : ", ", "'", name, "'");
  return concat("RenderOptions(mode='", mode_name(o.mode), "', filter='", filter_name(o.filter), "', spp=", o.spp,
                ", threads=", o.threads, ", aovs=[", aovs, "], max_depth=", o.max_depth,
                ", probe=", o.probe ? "<Probe>" : "None", ", fresnel='", kFresnelModeNames.name(o.fresnel),
                "', seed=", o.seed, o.environment_at_infinity ? ", environment_at_infinity=True" : "", ")");
}

void bind_render_options(py::module_& m) {
  py::class_<RenderOptions> options(
      m, "RenderOptions",
      "How to render (render/options.h): mode, filter, spp, threads, aovs, max_depth, probe, fresnel, "
      "seed, environment_at_infinity. The "
      "constructor validates the whole; the attributes check types and names, render() the rest.");
  options
      .def(py::init([](const py::object& mode, const py::object& filter, const py::object& spp,
                       const py::object& threads, const py::object& aovs, const py::object& max_depth,
                       const py::object& probe, const py::object& fresnel, const py::object& seed,
                       const py::object& environment_at_infinity) {
             RenderOptions o;
             const py::object values[] = {mode, filter,  spp,  threads, aovs, max_depth,
                                          probe, fresnel, seed, environment_at_infinity};
             for (std::size_t k = 0; k < render_option_names().size(); ++k)
               set_render_option(o, render_option_names()[k], values[k]);
             validate(o);
             return o;
           }),
           py::arg("mode") = "envmap", py::arg("filter") = "bilinear", py::arg("spp") = 1,
           py::arg("threads") = 0, py::arg("aovs") = py::tuple(), py::arg("max_depth") = 8,
           py::arg("probe") = py::none(), py::arg("fresnel") = "split", py::arg("seed") = 0,
           py::arg("environment_at_infinity") = false)
      .def_property(
          "mode", [](const RenderOptions& o) { return std::string(mode_name(o.mode)); },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "mode", v); },
          "\"envmap\", \"fixed-function\" or \"raytrace\".")
      .def_property(
          "filter", [](const RenderOptions& o) { return std::string(filter_name(o.filter)); },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "filter", v); },
          "Environment-map filter: \"nearest\", \"bilinear\", \"trilinear\" or \"area\".")
      .def_property(
          "spp", [](const RenderOptions& o) { return o.spp; },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "spp", v); },
          "Samples per pixel, 1..4096.")
      .def_property(
          "threads", [](const RenderOptions& o) { return o.threads; },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "threads", v); },
          "Worker threads, 0 = all hardware threads.")
      .def_property(
          "aovs", [](const RenderOptions& o) { return aov_names(o.aovs); },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "aovs", v); },
          "Names of the auxiliary outputs (envmap.render.AOVS), in their fixed order.")
      .def_property(
          "max_depth", [](const RenderOptions& o) { return o.max_depth; },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "max_depth", v); },
          "Raytrace mode: most surface interactions of a path, 1..64.")
      .def_property(
          "probe", [](const RenderOptions& o) { return probe_object(o.probe); },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "probe", v); },
          "Envmap mode: an envmap.Probe read instead of the scene's environment, or None.")
      .def_property(
          "fresnel", [](const RenderOptions& o) { return std::string(kFresnelModeNames.name(o.fresnel)); },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "fresnel", v); },
          "Raytrace mode, glass: \"split\" follows reflection and transmission weighted by Fresnel "
          "(deterministic), \"sample\" one of them with probability F (as Mitsuba and pbrt).")
      .def_property(
          "seed", [](const RenderOptions& o) { return o.seed; },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "seed", v); },
          "Raytrace mode with fresnel=\"sample\": the seed of its random numbers (the image is a pure "
          "function of it, for any thread count).")
      .def_property(
          "environment_at_infinity", [](const RenderOptions& o) { return o.environment_at_infinity; },
          [](RenderOptions& o, const py::object& v) { set_render_option(o, "environment_at_infinity", v); },
          "Raytrace mode: every ray after the primary hit (and every shadow ray) reads the map, never the "
          "scene: the reference of compare()'s error decomposition (docs/compare.md).")
      .def("copy", [](const RenderOptions& o) { return o; }, "A copy.")
      .def("__copy__", [](const RenderOptions& o) { return o; })
      .def("__deepcopy__", [](const RenderOptions& o, const py::object&) { return o; }, py::arg("memo"))
      .def("__repr__", &options_repr);
}

// `options` (None = the defaults) with the keyword arguments set, validated.
RenderOptions options_with(const py::object& options, const py::kwargs& kwargs, const char* function) {
  RenderOptions base;
  if (!options.is_none()) {
    if (!py::isinstance<RenderOptions>(options)) {
      throw InvalidArgument(concat("options: expected an envmap.RenderOptions or None, got ",
                                   std::string(py::str(py::type::of(options).attr("__name__")))));
    }
    base = options.cast<const RenderOptions&>();
  }
  RenderOptions result = render_options(std::move(base), kwargs, function);
  validate(result);
  return result;
}

void bind_render_function(py::module_& m) {
  m.def(
      "render",
      [](const Scene& scene, const Camera& camera, const py::object& options_arg, const py::object& progress,
         const py::kwargs& kwargs) {
        const RenderOptions options = options_with(options_arg, kwargs, "render");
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
        py::dict profile;  // render_profile.h's RenderProfile
        profile["generate_ns"] = result.profile.generate_ns;
        profile["intersect_ns"] = result.profile.intersect_ns;
        profile["shade_ns"] = result.profile.shade_ns;
        profile["rays"] = result.profile.rays;
        profile["secondary_intersect_ns"] = result.profile.secondary_intersect_ns;
        profile["secondary_rays"] = result.profile.secondary_rays;
        profile["lookup_ns"] = result.profile.lookup_ns;
        profile["lookups"] = result.profile.lookups;
        return py::make_tuple(array_from_image(std::move(result.image)), arrays, profile);
      },
      py::arg("scene"), py::arg("camera"), py::arg("options") = py::none(), py::arg("progress") = py::none(),
      "Renders with `options` (a RenderOptions, None = the defaults) and the keyword arguments (its "
      "fields) over them; returns (image H x W x 3 float32, {aov name: array}, {stage: ns summed over "
      "threads, and rays}: render_profile.h's RenderProfile). The GIL is released while it runs.");
}

void bind_overrides(py::module_& m) {
  m.def(
      "apply_overrides",
      [](Camera camera, RenderOptions options, const py::object& declared_probe,
         const std::optional<std::string>& mode, const std::optional<std::string>& filter,
         std::optional<int> spp, std::optional<int> threads, std::optional<int> max_depth,
         const std::optional<std::vector<std::string>>& aovs, std::optional<int> width,
         std::optional<int> height, const std::optional<std::string>& fresnel, std::optional<int> seed) {
        RenderOverrides o;
        if (fresnel) o.fresnel = kFresnelModeNames.parse(*fresnel);
        if (seed) {
          if (*seed < 0) throw InvalidArgument(concat("seed: expected an integer >= 0, got ", *seed));
          o.seed = std::uint32_t(*seed);
        }
        if (mode) o.mode = parse_mode(*mode);
        if (filter) o.filter = parse_filter(*filter);
        o.spp = spp;
        o.threads = threads;
        o.max_depth = max_depth;
        if (aovs) {
          o.aovs = AovSet();
          for (const std::string& name : *aovs) o.aovs->add(parse_aov(name));
        }
        o.width = width;
        o.height = height;
        apply(o, camera, options, option_probe(declared_probe));
        return py::make_tuple(camera, options);
      },
      py::arg("camera"), py::arg("options"), py::arg("declared_probe") = py::none(), py::kw_only(),
      py::arg("mode") = py::none(), py::arg("filter") = py::none(), py::arg("spp") = py::none(),
      py::arg("threads") = py::none(), py::arg("max_depth") = py::none(), py::arg("aovs") = py::none(),
      py::arg("width") = py::none(), py::arg("height") = py::none(), py::arg("fresnel") = py::none(),
      py::arg("seed") = py::none(),
      "A scene file's (camera, options) with the command-line overrides given (not None) applied, as "
      "envmap-render applies its flags (render/overrides.h): the declared probe is used in envmap mode "
      "only; the options are validated.");
}

}  // namespace

void bind_render(py::module_& m) {
  bind_materials(m);
  bind_camera(m);
  bind_scene(m);
  bind_render_options(m);
  bind_render_function(m);
  bind_overrides(m);
}

}  // namespace envmap::bindings
