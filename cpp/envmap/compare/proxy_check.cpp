#include "envmap/compare/proxy_check.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <variant>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/geometry/ray.h"
#include "envmap/image/image.h"
#include "envmap/material/material.h"
#include "envmap/render/options.h"
#include "envmap/render/path_label.h"
#include "envmap/render/raytrace_renderer.h"

namespace envmap {
namespace {

bool is_specular(const Material& m) {
  return std::holds_alternative<Mirror>(m) || std::holds_alternative<Glass>(m);
}

Vec3 vec3_at(const Image& image, std::size_t p) {
  const float* v = image.data() + 3 * p;
  return Vec3(v[0], v[1], v[2]);
}

float max_abs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

}  // namespace

float proxy_size(const Probe& probe) {
  switch (probe.parallax()) {
    case Parallax::None:
      return 0.0f;
    case Parallax::Box:
      return glm::length(probe.box().max - probe.box().min);
    case Parallax::Sphere:
      return 2.0f * probe.sphere().radius;
  }
  return 0.0f;
}

bool proxy_disagrees(const Probe& probe, const Vec3& point, const Vec3& dir,
                     const std::optional<Vec3>& scene_hit) {
  if (probe.parallax() == Parallax::None) return false;
  const std::optional<Vec3> proxy_hit = probe.proxy_exit(point, dir);
  if (!proxy_hit || !scene_hit) return proxy_hit.has_value() != scene_hit.has_value();
  return glm::length(*proxy_hit - *scene_hit) > kProxyTolerance * proxy_size(probe);
}

void label_proxy_errors(const Scene& scene, const Camera& camera, const Probe& probe,
                        const RenderResult& raytrace, int threads, std::vector<std::uint8_t>& labels,
                        std::vector<std::uint32_t>& flags) {
  if (probe.parallax() == Parallax::None) return;
  const Image* position = raytrace.aov(Aov::Position);
  const Image* normal = raytrace.aov(Aov::Normal);
  const Image* object_id = raytrace.aov(Aov::ObjectId);
  const Image* depth = raytrace.aov(Aov::Depth);
  if (!position || !normal || !object_id || !depth) {
    throw InvalidArgument(
        "label_proxy_errors: the raytrace render lacks the position/normal/object_id/depth AOVs");
  }
  const int w = camera.width(), h = camera.height();
  const std::size_t n = std::size_t(w) * std::size_t(h);
  if (position->width() != w || position->height() != h || labels.size() != n || flags.size() != n) {
    throw InvalidArgument(concat("label_proxy_errors: the render, labels and flags are not all ", w, "x", h));
  }
  const EmbreeScene& accel = scene.embree_scene(false);  // geometry id = object id
  const auto& objects = scene.objects();
  parallel_for(n, 1024, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const float id = object_id->data()[p];
      if (id < 0.0f) continue;
      const SceneObject& object = objects[std::size_t(id)];
      if (object.role != Role::Object || !is_specular(object.material)) continue;
      // The envmap mode's lookup ray: the pixel-centre ray reflected about the (facing) normal.
      // Both intersections start at the offset origin, so the offset moves them alike.
      const Vec3 d = camera.ray(int(p % std::size_t(w)), int(p / std::size_t(w)), 0, 1).direction;
      const Vec3 nrm = vec3_at(*normal, p);
      const Vec3 hit_point = vec3_at(*position, p);
      Ray ray;
      ray.direction = d - 2.0f * glm::dot(d, nrm) * nrm;
      const float t = depth->data()[p];
      const float scale = std::max({max_abs(hit_point), max_abs(camera.eye()), t});
      ray.origin = hit_point + kRayOffset * scale * nrm;
      const std::optional<Hit> hit = accel.intersect(ray);
      if (hit && objects[hit->geometry_id].role == Role::Object) continue;  // SELF / INTER
      std::optional<Vec3> scene_hit;
      if (hit) scene_hit = ray.origin + hit->t * ray.direction;
      if (!proxy_disagrees(probe, ray.origin, ray.direction, scene_hit)) continue;
      flags[p] |= label_bit(Label::Proxy);
      if (labels[p] == std::uint8_t(Label::Agree) || labels[p] == std::uint8_t(Label::Parallax))
        labels[p] = std::uint8_t(Label::Proxy);
    }
  });
}

}  // namespace envmap
