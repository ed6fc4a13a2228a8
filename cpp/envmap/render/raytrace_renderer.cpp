#include "envmap/render/raytrace_renderer.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <variant>

#include "envmap/core/fixed_stack.h"
#include "envmap/material/lighting.h"
#include "envmap/material/shading.h"
#include "envmap/render/rough_sampling.h"
#include "envmap/scene/surface.h"

namespace envmap {
namespace {

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

float max_component(const Color& c) { return std::max({c.r, c.g, c.b}); }

// Sampled by rough_sampling.h (alpha 0 is the smooth material's delta lobes).
bool is_rough(const Material& m) {
  if (const auto* r = std::get_if<RoughMirror>(&m)) return r->alpha > 0.0f;
  if (const auto* r = std::get_if<RoughGlass>(&m)) return r->alpha > 0.0f;
  return false;
}

// Followed lobe by lobe and classified (path_label.h): smooth, or rough of alpha 0.
bool is_specular(const Material& m) {
  return std::holds_alternative<Mirror>(m) || std::holds_alternative<Glass>(m) ||
         ((std::holds_alternative<RoughMirror>(m) || std::holds_alternative<RoughGlass>(m)) && !is_rough(m));
}

// A rough material's specular skeleton (path_label.h): the same material of alpha 0, which
// interact() shades exactly as Mirror / Glass.
Material skeleton_of(const Material& m) {
  Material out = m;
  if (auto* r = std::get_if<RoughMirror>(&out)) r->alpha = 0.0f;
  if (auto* r = std::get_if<RoughGlass>(&out)) r->alpha = 0.0f;
  return out;
}

// The offset of a secondary ray's origin from the hit point p (see the header): float hit points
// carry an error of a few ulps of the largest of |p|, the distance travelled and the origin.
float ray_offset(const Vec3& p, const Ray& ray, float t) {
  const Vec3 a = glm::abs(p), o = glm::abs(ray.origin);
  const float scale = std::max({a.x, a.y, a.z, o.x, o.y, o.z, t});
  return kRayOffset * std::max(scale, std::numeric_limits<float>::min());
}

// The frame a Glass decides entering or leaving with, as Mitsuba 3 and pbrt-v4 do: by the side
// of the SHADING normal the ray arrives from (their cos_theta_i in the shading frame; a ray
// exactly in the tangent plane counts as outside, like Mitsuba's fresnel()). surface_point()
// turned the normal by the geometric side; near silhouettes of smooth meshes the two disagree.
ShadingFrame arrival_frame(const SurfacePoint& sp, const Vec3& incident) {
  const Vec3 outward = sp.front_face ? sp.normal : -sp.normal;
  const bool outside = glm::dot(outward, incident) <= 0.0f;
  return {outside ? outward : -outward, outside, sp.curvature};
}

// The factor a Glass transmission scales radiance by, (n1 / n2)^2 with shading.cpp's n1/n2 of
// `frame` (radiance is compressed by n^2 in a denser medium; Mitsuba 3's dielectric and pbrt-v4's
// DielectricBxDF apply the same in radiance transport). 1 for everything else.
float transmission_scale(const Material& material, const ShadingFrame& frame) {
  float ior = 0.0f;
  if (const auto* glass = std::get_if<Glass>(&material)) ior = glass->ior;
  if (const auto* rough = std::get_if<RoughGlass>(&material)) ior = rough->ior;
  if (ior == 0.0f) return 1.0f;
  const float eta = frame.front_face ? 1.0f / ior : ior;
  return eta * eta;
}

// Whether a material has an inside a ray can travel in (a medium: absorption, labels).
bool has_interior(const Material& material) {
  return std::holds_alternative<Glass>(material) || std::holds_alternative<RoughGlass>(material);
}

// Accumulates the classification of one path (path_label.h's rules).
struct Classifier {
  PathLabel result;
  void event(Label code, bool dominant) {
    result.flags |= label_bit(code);
    if (code == Label::Tir) result.flags |= label_bit(Label::Refraction);
    if (dominant && result.label == Label::Agree) result.label = code;
  }
};

}  // namespace

// One pending ray of a path. `width` is the ray cone's width at the origin, `spread` its angle.
struct RaytraceRenderer::Frame {
  Ray ray;
  Color weight{1.0f};
  float width = 0.0f;
  float spread = 0.0f;
  float radiance_scale = 1.0f;  // product of transmission_scale() so far (1 again once back outside)
  std::uint32_t inside = kOutside;  // the glass object the ray travels in
  std::uint32_t from = kOutside;    // the object the ray leaves
  int depth = 0;                    // interactions before this ray
  bool dominant = true;
  float bsdf_pdf = 0.0f;            // sampled from a rough BSDF with this density (0: not), for MIS
  bool labelled = true;             // takes part in the classification (not after a lit hit)
};

// One path in flight: what it starts from, its stack of pending rays and what it has found.
// trace_from() runs one path to its end; shade_many() runs a tile's paths in rounds of one ray
// each (a wavefront), so that their rays are intersected together.
struct RaytraceRenderer::Path {
  void start(const Ray& ray, const std::optional<Hit>& hit, float spread_angle, ShadedSample* aovs,
             const SampleKey& sample_key, bool skeleton_only, DeferredRadiance* terms, std::uint32_t term_slot) {
    primary_ray = &ray;
    primary_hit = &hit;
    spread = spread_angle;
    primary = aovs;
    key = sample_key;
    skeleton = skeleton_only;
    deferred = terms;
    slot = term_slot;
    stack.clear();
    classifier = Classifier{};
    classify = irradiance = rough_primary = light_drawn = false;
    out = TracedPath{};
  }

  const Ray* primary_ray = nullptr;  // the caller's, alive until finish()
  const std::optional<Hit>* primary_hit = nullptr;
  float spread = 0.0f;
  ShadedSample* primary = nullptr;  // receives the primary hit's AOVs (nullptr: not wanted)
  SampleKey key;
  bool skeleton = false;  // trace the specular skeleton (trace_from's `skeleton`)
  DeferredRadiance* deferred = nullptr;  // takes the radiance as terms of `slot` (else out.color)
  std::uint32_t slot = 0;

  // At most one pending sibling per depth (binary splits; the ray being shaded is `current`).
  FixedStack<Frame, kMaxRaytraceDepth + 2> stack;  // uninitialised storage: see fixed_stack.h
  Frame current;  // popped by next_ray(), waiting for its hit
  EnvironmentSampler::Sample light;  // rough_hit()'s environment sample at current, if light_drawn
  bool light_drawn = false;          // shade_many() drew it with its round's
  Classifier classifier;
  bool classify = false;
  bool irradiance = false;     // the primary hit is labelled IRRADIANCE (path_label.h)
  bool rough_primary = false;  // labelled by its skeleton afterwards (path_label.h's LOBE rule)
  TracedPath out;              // out.color: the radiance when not deferred
};

// The state of shade_many()'s wavefront: its paths and the arrays of a round.
struct RaytraceRenderer::Wavefront {
  std::array<Path, kWavefrontPaths> paths;
  std::array<std::uint32_t, kWavefrontPaths> waiting;  // paths whose current ray waits for its hit
  std::array<Ray, kWavefrontPaths> batch;               // their rays
  std::array<std::optional<Hit>, kWavefrontPaths> found;  // and hits
  std::array<float, kWavefrontPaths> light_u1, light_u2;  // the round's environment samples
  std::array<std::uint32_t, kWavefrontPaths> drawing;     // (the paths they are drawn for)
  std::array<EnvironmentSampler::Sample, kWavefrontPaths> lights;
};

RaytraceRenderer::RaytraceRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options)
    : RaytraceRenderer(scene, options, camera.pixel_spread_angle(), false) {
  m_eye_from_world = camera.eye_from_world();
}

RaytraceRenderer::RaytraceRenderer(const Scene& scene, const RenderOptions& options, float primary_spread,
                                   bool exclude_objects)
    : m_scene(scene),
      m_options(options),
      m_max_depth(options.environment_at_infinity ? 1 : options.max_depth),
      m_label_rough(options.aovs.contains(Aov::Label) || options.aovs.contains(Aov::Flags)),
      m_spread(primary_spread) {
  validate(options);
  for (const SceneObject& object : scene.objects()) {
    const bool lit = std::holds_alternative<Diffuse>(object.material) || std::holds_alternative<Phong>(object.material);
    if ((is_rough(object.material) || lit) && scene.environment()) m_env_sampler = environment_sampler(scene.environment());
  }
  if (!exclude_objects && !scene.objects().empty()) {
    m_accel = &scene.embree_scene(false);
    return;
  }
  // An Embree scene of the visible objects only (possibly none), with its id table.
  m_own_accel = std::make_unique<EmbreeScene>();
  for (const SceneObject& object : scene.objects()) {
    if (exclude_objects && object.role == Role::Object) continue;
    if (object.is_sphere) {
      m_own_accel->add_sphere(object.center, object.radius);
    } else {
      m_own_accel->add_mesh(object.mesh);
    }
    m_object_of_geometry.push_back(object.id);
  }
  m_own_accel->commit();
  m_accel = m_own_accel.get();
}

RaytraceRenderer::~RaytraceRenderer() = default;

std::optional<Hit> RaytraceRenderer::intersect(const Ray& ray) const { return m_accel->intersect(ray); }

std::uint32_t RaytraceRenderer::object_index(const Hit& hit) const {
  return m_object_of_geometry.empty() ? hit.geometry_id : m_object_of_geometry[hit.geometry_id];
}

bool RaytraceRenderer::draws_light(const SceneObject& object) const {
  // step()'s sampled steps: rough materials and the Lambert lobe of lit ones, with a map.
  return m_env_sampler && (is_rough(object.material) || is_lit(object.material));
}

Color RaytraceRenderer::environment(const Vec3& direction, float cone_angle) const {
  return m_scene.environment()->sample(direction, m_options.filter, cone_angle);
}

ShadedSample RaytraceRenderer::shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey& key) const {
  // One path through the wavefront of shade_many(): its rays are intersected as the tile's are.
  ShadedSample out;
  shade_many(&ray, &hit, &key, 1, &out);
  return out;
}

TracedPath RaytraceRenderer::trace(const Ray& ray, float spread_angle, const SampleKey& key) const {
  return trace_from(ray, intersect(ray), spread_angle, key, false);
}

void RaytraceRenderer::shade_many(const Ray* rays, const std::optional<Hit>* hits, const SampleKey* keys,
                                  std::size_t count, ShadedSample* out, RenderProfile* profile) const {
  // Each sample is filled in place: begin() and step() write its AOVs (not its colour, which the
  // deferred terms sum into, flushes included).
  for (std::size_t p = 0; p < count; ++p) out[p] = ShadedSample{};
  DeferredRadiance deferred(*m_scene.environment(), m_options.filter, out, profile);
  // The paths in flight and the rounds' arrays, made once per thread and reused by every call
  // (1.4 MB; made per call, the round arrays' member initialisers cost 4 % of a mirror render):
  // nothing in here runs other tasks, so no call nests in another's.
  thread_local std::unique_ptr<Wavefront> wavefront = std::make_unique<Wavefront>();
  auto& [paths, waiting, batch, found, light_u1, light_u2, drawing, lights] = *wavefront;
  for (std::size_t base = 0; base < count; base += kWavefrontPaths) {
    const std::size_t n = std::min(kWavefrontPaths, count - base);
    std::size_t w = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t p = base + k;
      if (!hits[p]) {  // most pixels of many images: no path to start (begin()'s miss, then finish())
        escape_primary(rays[p], deferred, std::uint32_t(p), out[p]);
        continue;
      }
      Path& path = paths[k];
      path.start(rays[p], hits[p], m_spread, &out[p], keys[p], false, &deferred, std::uint32_t(p));
      if (begin(path)) waiting[w++] = std::uint32_t(k);
    }
    // Rounds: every waiting path's ray gets its hit (round 0: the primary hits, known), then
    // each path takes its step and, if it goes on, waits with its next ray. Round r holds each
    // path's r-th ray, so how a ray is intersected depends on it alone, never on the other
    // rays (shade() of one ray gives shade_many()'s bits; Embree's lanes are independent).
    for (int round = 0; w > 0; ++round) {
      if (round > 0) {
        const ProfileClock::time_point start = profile ? ProfileClock::now() : ProfileClock::time_point{};
        for (std::size_t i = 0; i < w; ++i) batch[i] = paths[waiting[i]].current.ray;
        m_accel->intersect_many(batch.data(), found.data(), w,
                                round <= kCoherentRounds ? RayCoherence::Coherent : RayCoherence::Scattered);
        if (profile) {
          profile->secondary_intersect_ns += nanoseconds(start, ProfileClock::now());
          profile->secondary_rays += double(w);
        }
      }
      // The environment samples rough_hit() will draw, drawn for the round at once.
      if (m_env_sampler) {
        std::size_t m = 0;
        for (std::size_t i = 0; i < w; ++i) {
          Path& path = paths[waiting[i]];
          const std::optional<Hit>& hit = round == 0 ? *path.primary_hit : found[i];
          path.light_drawn = false;
          if (!hit || path.current.depth == m_max_depth) continue;
          if (!draws_light(m_scene.objects()[object_index(*hit)])) continue;
          light_numbers(path.key, std::uint32_t(path.current.depth), light_u1[m], light_u2[m]);
          drawing[m++] = waiting[i];
        }
        m_env_sampler->sample_many(light_u1.data(), light_u2.data(), m, lights.data());
        for (std::size_t t = 0; t < m; ++t) {
          paths[drawing[t]].light = lights[t];
          paths[drawing[t]].light_drawn = true;
        }
      }
      std::size_t still = 0;
      for (std::size_t i = 0; i < w; ++i) {
        Path& path = paths[waiting[i]];
        step(path, round == 0 ? *path.primary_hit : found[i]);
        if (next_ray(path)) waiting[still++] = waiting[i];
      }
      w = still;
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (!hits[base + k]) continue;  // escape_primary() labelled it
      const TracedPath path = finish(paths[k]);
      out[base + k].label = std::uint8_t(path.label.label);
      out[base + k].flags = path.label.flags;
    }
  }
  deferred.flush();
}

TracedPath RaytraceRenderer::trace_from(const Ray& primary_ray, const std::optional<Hit>& primary_hit,
                                        float spread, const SampleKey& key, bool skeleton) const {
  Path path;
  path.start(primary_ray, primary_hit, spread, nullptr, key, skeleton, nullptr, 0);
  if (begin(path)) step(path, primary_hit);
  while (next_ray(path)) step(path, intersect(path.current.ray));
  return finish(path);
}

void RaytraceRenderer::add(Path& path, const Color& c) const {
  if (path.deferred) {
    path.deferred->add(path.slot, c);
  } else {
    path.out.color += c;
  }
}

void RaytraceRenderer::escape(Path& path, const Frame& fr, float scale) const {
  const bool weighted = fr.bsdf_pdf > 0.0f;
  const float mis = weighted ? escape_weight(m_env_sampler.get(), fr.bsdf_pdf, fr.ray.direction) : 1.0f;
  add_map(path, fr.weight * scale, fr.ray.direction, fr.spread, weighted, mis);
}

void RaytraceRenderer::add_map(Path& path, const Color& factor, const Vec3& direction, float spread, bool weighted,
                               float mis) const {
  if (path.deferred) {
    path.deferred->add_lookup(path.slot, factor, direction, spread, weighted, mis);
    return;
  }
  const Color l = factor * environment(direction, spread);
  path.out.color += weighted ? l * mis : l;
}

void RaytraceRenderer::push(Path& path, const Frame& child) const {
  if (max_component(child.weight) < kMinBranchWeight) {
    escape(path, child);
  } else {
    path.stack.push(child);
  }
}

void RaytraceRenderer::escape_primary(const Ray& ray, DeferredRadiance& deferred, std::uint32_t slot,
                                      ShadedSample& out) const {
  // begin()'s miss through escape() (weight 1, no MIS), then finish()'s label: BACKGROUND, no flags.
  deferred.add_lookup(slot, Color(1.0f), ray.direction, m_spread, false, 1.0f);
  out.direction = ray.direction;
  out.label = std::uint8_t(Label::Background);
  out.flags = 0;
}

bool RaytraceRenderer::begin(Path& path) const {
  Frame& first = path.current;
  first = Frame{};
  first.ray = *path.primary_ray;
  first.spread = path.spread;
  if (*path.primary_hit) return true;  // max_depth >= 1: the primary hit is always shaded
  // A primary ray that hits nothing reads the map (label BACKGROUND, no flags) without a step.
  // Only trace_from()'s paths get here: shade_many() takes its misses to escape_primary().
  escape(path, first, first.radiance_scale);
  return false;
}

bool RaytraceRenderer::next_ray(Path& path) const {
  while (!path.stack.empty()) {
    path.stack.pop(path.current);
    const Frame& f = path.current;
    // A ray past the last interaction is intersected only to classify what it misses.
    if (f.depth == m_max_depth && !(path.classify && f.labelled)) {
      escape(path, f);
      continue;
    }
    return true;
  }
  return false;
}

void RaytraceRenderer::step(Path& path, const std::optional<Hit>& hit) const {
  const auto& objects = m_scene.objects();
  const Frame& f = path.current;  // step() pushes children onto the stack, never into current
  const Vec3& d = f.ray.direction;
  ShadedSample* primary = path.primary;
  if (!hit) {  // a secondary ray (a primary miss ends in begin())
    escape(path, f, f.radiance_scale);
    return;
  }
  const std::uint32_t id = object_index(*hit);
  const SceneObject& object = objects[id];
  Color weight = f.weight;  // Beer-Lambert along a segment inside glass
  if (const auto* medium = f.inside != kOutside ? std::get_if<Glass>(&objects[f.inside].material) : nullptr) {
    if (medium->absorption != Color(0.0f)) weight *= glm::exp(-medium->absorption * hit->t);
  }

  Label event = Label::Agree;  // Agree = no event
  if (f.depth == 0) {
    path.rough_primary = object.role == Role::Object && is_rough(object.material);
    path.classify = object.role == Role::Object &&
                    (is_specular(object.material) || (path.skeleton && path.rough_primary)) &&
                    !m_options.environment_at_infinity;  // no ray after the primary hit is intersected
    path.classifier.result.label = object.role == Role::Object ? Label::Agree : Label::Background;
    if (object.role == Role::Object && is_lit(object.material) && m_env_sampler && !m_env_sampler->black()) {
      path.classifier.result.label = Label::Irradiance;
      path.classifier.result.flags = label_bit(Label::Irradiance);
      path.irradiance = true;
    }
  } else if (path.classify && f.labelled) {
    const bool is_object = object.role == Role::Object;
    if (f.inside != kOutside) {
      event = id == f.inside ? Label::Refraction : is_object ? Label::Inter : Label::Parallax;
    } else {
      event = id == f.from ? Label::Self : is_object ? Label::Inter : Label::Parallax;
    }
  }
  if (f.depth == m_max_depth) {  // cut: classify, then read the map as if the ray escaped
    if (event != Label::Agree) path.classifier.event(event, f.dominant);
    path.classifier.event(Label::Depth, f.dominant);
    escape(path, f);  // as next_ray()'s unclassified cut
    return;
  }

  // Object-space data (a sphere's uv: atan2 and acos) only for a surface texture mapping.
  const SurfacePoint sp = surface_point(object, f.ray, *hit, true, uses_surface_mapping(object.material));
  const Vec3& n = sp.normal;
  const RayCone cone{f.width + f.spread * hit->t, f.spread};  // the cone at the hit
  const Vec3& ng = hit->geometric_normal;                     // outward (winding / sphere)
  const Vec3 facing_ng = sp.front_face ? ng : -ng;
  const float offset = ray_offset(sp.position, f.ray, hit->t);
  const ShadingFrame frame = arrival_frame(sp, d);
  const Interaction in = path.skeleton && is_rough(object.material)
                             ? interact(skeleton_of(object.material), frame, d, cone, GlassTint::Entering)
                             : interact(object.material, frame, d, cone, GlassTint::Entering);
  if (f.depth == 0 && primary) {
    primary->depth = hit->t;
    primary->position = sp.position;
    primary->normal = n;
    primary->object_id = float(id);
    primary->direction = in.direction;
  }
  // TIR leaving the glass the ray travels in: the second interface totally reflects.
  if (event == Label::Refraction && in.tir) event = Label::Tir;
  if (event != Label::Agree) path.classifier.event(event, f.dominant);

  // A sampled step (rough surfaces; Diffuse / Phong's Lambert lobe): the next-event estimate
  // is added, the BSDF-sampled child pushed. `scale`: the radiance factor of a transmission.
  auto sampled_step = [&](float scale) {
    const RoughChild next = rough_hit(*in.bsdf, -d, sp.position, facing_ng, offset, scale, f.depth, path.key,
                                      path.light_drawn ? &path.light : nullptr);
    if (next.lit) add_map(path, weight * f.radiance_scale * next.light_weight, next.light_direction, f.spread, false, 1.0f);
    if (next.continues) {
      Frame child;
      child.ray = next.ray;
      child.weight = weight * next.weight;
      child.width = cone.width;
      child.spread = f.spread;
      child.radiance_scale = f.radiance_scale * (next.transmitted ? scale : 1.0f);
      // The medium as for smooth glass below (a rough mirror has no interior).
      const bool goes_in = glm::dot(ng, next.ray.direction) < 0.0f;
      child.inside = !has_interior(object.material) ? f.inside
                     : goes_in                      ? id
                     : f.inside == id               ? kOutside
                                                    : f.inside;
      child.from = id;
      child.depth = f.depth + 1;
      child.dominant = f.dominant;
      child.bsdf_pdf = next.pdf;
      child.labelled = f.labelled && !in.lit;
      push(path, child);
    }
  };
  if (in.rough()) {  // sampled: next-event estimation of the map and one BSDF-sampled child
    sampled_step(transmission_scale(object.material, frame));
    return;
  }
  if (in.lobe_count > 0) {  // specular: the path goes on along every lobe (Split) or one (Sample)
    std::array<Frame, 2> children;
    int dominant = 0;  // the heaviest lobe (the first on ties) carries the path's dominance
    for (int k = 0; k < in.lobe_count; ++k) {
      const Lobe& lobe = in.lobes[k];
      Frame& c = children[k];
      // Glass: the origin moves to the side of the geometric surface the child leaves into
      // (as Mitsuba's spawn_ray, pbrt's OffsetRayOrigin): a lobe about the shading normal may
      // leave on the other side than its kind suggests. A mirror's reflection always starts
      // on the side the ray came from (near silhouettes it may then hit the mirror: SELF).
      const bool goes_in = has_interior(object.material) ? glm::dot(ng, lobe.direction) < 0.0f : !sp.front_face;
      c.ray.origin = sp.position + (goes_in ? -offset : offset) * ng;
      c.ray.direction = lobe.direction;
      c.weight = weight * lobe.fresnel * lobe.tint;
      c.width = cone.width;
      c.spread = lobe.spread;
      c.radiance_scale = f.radiance_scale;
      if (lobe.kind == LobeKind::Transmission) c.radiance_scale *= transmission_scale(object.material, frame);
      // The medium (for absorption and labels only): a child into a glass's interior travels
      // in it; one out of it leaves it if the ray was in it, else stays where it was. A
      // mirror has no interior (a ray off either side stays in what it travelled in).
      c.inside = !has_interior(object.material) ? f.inside : goes_in ? id : f.inside == id ? kOutside : f.inside;
      c.from = id;
      c.depth = f.depth + 1;
      c.labelled = f.labelled;
      if (max_component(c.weight) > max_component(children[dominant].weight)) dominant = k;
    }
    if (in.lobe_count == 2 && m_options.fresnel == FresnelMode::Sample) {
      // One lobe, reflection with probability F: its weight F / P(F) = 1 (and 1 - F over
      // 1 - F for transmission), so only the tint stays. The path is one chain, so its
      // depth names the draw uniquely.
      const int k = uniform_float(path.key, std::uint32_t(f.depth)) < in.lobes[0].fresnel ? 0 : 1;
      Frame& chosen = children[k];
      chosen.weight = weight * in.lobes[k].tint;
      chosen.dominant = f.dominant;
      push(path, chosen);
      return;
    }
    // Pushed last first, so lobes[0] (the reflection) is traced first.
    for (int k = in.lobe_count - 1; k >= 0; --k) {
      children[k].dominant = f.dominant && k == dominant;
      push(path, children[k]);
    }
    return;
  }
  Color c = in.emission;
  if (in.lit) {
    const Light& light = m_scene.light();
    // The shadow ray: only where the light is in front of the surface (else only ambient anyway).
    const Vec3 to_light = light.position - sp.position;
    const float distance = glm::length(to_light);
    bool lit = distance > 0.0f && glm::dot(n, to_light) > 0.0f;
    if (lit) {
      Ray shadow;
      shadow.origin = sp.position + offset * facing_ng;
      shadow.direction = to_light / distance;
      shadow.t_max = distance - offset;
      lit = m_options.environment_at_infinity || !m_accel->occluded(shadow);
    }
    const LitSurface& surface = in.lit->surface;
    c = lit ? fixed_function_lighting(surface, light, light.position, sp.position, n, -d)
            : surface.ambient_diffuse * light.ambient;
    const TextureStage& stage = in.lit->texture;
    if (stage.source == TextureStage::Source::Environment) {
      // A texture lookup (GL_REFLECTION_MAP), not a ray: the map, unoccluded.
      c = texture_stage(stage, c, Vec4(environment(stage.direction, stage.spread), 1.0f));
    } else if (stage.source == TextureStage::Source::Image) {
      const Vec2 uv = texture_coordinates(object, stage, sp, m_eye_from_world);
      if (f.depth == 0 && primary) primary->uv = uv;
      c = texture_stage(stage, c, sample_stage(stage, uv));
    }
  }
  add(path, weight * f.radiance_scale * c);
  // Diffuse / Phong are lit by the environment too, after the texture stage (untextured):
  // Lambert of the colour, sampled as a rough surface, the path going on (inter-reflection).
  if (in.lit && m_env_sampler) sampled_step(1.0f);
}

TracedPath RaytraceRenderer::finish(Path& path) const {
  TracedPath out;
  out.color = path.out.color;
  out.label = path.classifier.result;
  if (!path.classify && !path.irradiance) out.label.flags = 0;
  // Only on the sample whose label is kept: render.cpp's AOV pass through the pixel centres
  // (sample index spp, or 0 at 1 spp); the others' labels are discarded.
  const bool labelled_sample = path.key.sample == (m_options.spp > 1 ? std::uint32_t(m_options.spp) : 0u);
  if (path.rough_primary && !path.skeleton && m_label_rough && labelled_sample) {
    // LOBE (path_label.h): the skeleton's label, AGREE becoming LOBE, and LOBE's bit.
    out.label = trace_from(*path.primary_ray, *path.primary_hit, path.spread, path.key, true).label;
    if (out.label.label == Label::Agree) out.label.label = Label::Lobe;
    out.label.flags |= label_bit(Label::Lobe);
  }
  return out;
}

}  // namespace envmap
