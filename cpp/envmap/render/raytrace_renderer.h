#pragma once
/// True multi-bounce (Whitted) ray tracing, with the path classification
/// of path_label.h.
///
/// What a path does at a hit, by material (`weight` = product of tints and Fresnel factors so
/// far, RGB; the ray's radiance is added to the pixel times its weight):
///   - Mirror: continues along reflect(d, n), weight *= tint.
///   - Glass: eta = 1/ior entering, ior leaving, the normal turned to face the ray;
///     splits into the reflected branch (weight *= F, the exact unpolarised Fresnel reflectance)
///     and the transmitted one (weight *= 1 - F, and *= tint when ENTERING the glass: tint is
///     the transmittance of one passage through it, so a ray through a sphere is tinted once,
///     as in the envmap mode). Under total internal reflection everything is reflected.
///     Inside, weight *= exp(-absorption * length) per segment (Beer-Lambert; Glass::absorption)
///     that ends at a hit (a ray leaving an open mesh through nothing is not attenuated; a
///     branch cut by max_depth reads the map without its last segment's absorption).
///   - Emissive: its colour. Diffuse and Phong: the fixed-function lighting of lighting.h with
///     the scene's Light (ambient always; diffuse and specular only if a shadow ray from the
///     point to the light is unoccluded), textured as in the envmap mode (surface mappings;
///     texgen Sphere with the camera's eye space; texgen Reflection reads the environment map,
///     it being a texture lookup, not a ray). Then the environment (and whatever else the
///     path finds) through the Lambert lobe of the colour (Phong: `color`), sampled as a rough
///     surface (rough_hit(): next-event estimation of the map with a shadow ray, MIS with one
///     cosine-sampled child that goes on: inter-reflection within max_depth), added after
///     the texture stage (untextured).
///   - RoughMirror / RoughGlass with alpha > 0: sampled, not split (raytrace_rough.cpp,
///     rough_sampling.h): next-event estimation of the map with a shadow ray plus one
///     BSDF-sampled child whose map lookup, where it escapes, is MIS-weighted.
///   - Nothing hit: the environment map in the ray's direction.
/// A branch of weight < kMinBranchWeight (max RGB component) is not traced: it reads the map
/// in its direction. A path has at most max_depth interactions (the primary hit is the first);
/// the ray after the last one is still intersected, for the DEPTH classification, and reads
/// the map in its direction. So a white furnace (Mirror/Glass of tint 1 in a uniform map of
/// radiance 1) renders exactly 1 (up to float rounding of F + (1 - F)).
///
/// Inside and outside, decided as Mitsuba 3 and pbrt-v4 decide them, locally at each hit:
///   - Entering or leaving a Glass (n1/n2, the tint on entering): the side of the SHADING normal
///     the ray arrives from (outside iff dot(outward shading normal, d) <= 0). Near the
///     silhouettes of smooth meshes it can differ from the geometric side.
///   - A glass child ray's origin: moved off the GEOMETRIC surface to the side its direction
///     leaves into (a lobe about the shading normal can leave through the other side than its
///     kind). A mirror's reflection starts on the side the ray came from.
///   - Radiance: scaled by (n1/n2)^2 at every glass transmission (radiance transport across a
///     refractive interface, as both of them do; Frame::radiance_scale). It cancels on a path
///     that leaves everything it entered; reads of the map that stand for rays not traced
///     (culled, cut by max_depth) leave it out, as if the ray escaped.
///   - Only what needs a history tracks the object a ray travels in (Frame::inside): Beer-Lambert
///     absorption (the medium of the segment) and path_label.h's REFRACTION / SELF rules. A
///     child whose direction goes into an object's interior (geometric side) travels in it; one
///     going out of it leaves it if it travelled in it, else stays in what it travelled in
///     (one level: a ray entering B from inside A is in B, and out of B in nothing).
///   On a watertight mesh with consistent normals (a sphere, a torus) the decisions agree with
///   the tracked object everywhere except at silhouettes (tests/python/test_glass_inside.py:
///   a glass torus agrees with Mitsuba within its noise). Interpenetrating surfaces (the
///   teapot's spout, handle and lid ends inside its body) have no well-defined inside: both
///   renderers then refract at every surface as if each were the only one (docs/architecture.md).
///
/// Sampling and filtering are the envmap mode's: the same primary rays (render.cpp's tile loop
/// with Camera::sample_offset) and every map lookup through options.filter with the ray-cone
/// spread of material/shading.h (reflected_spread, refracted_spread), carried along each branch
/// (reflection adds 2 k w, refraction |1 - eta| k w at each interface), so a comparison
/// measures the approximation, not aliasing. The lobes at each hit are material/shading.h's
/// interact() with GlassTint::Entering.
///
/// Self-intersection: a secondary ray starts at the hit point moved along the geometric normal
/// (to the side the ray leaves into) by kRayOffset * max(|p|_inf, |o|_inf, t): |p|_inf the hit
/// point's largest coordinate, |o|_inf the incoming ray origin's, t the distance travelled.
/// Float hit points are accurate to a few 1e-7 of these, so the offset is scale-free (a scene
/// a millimetre across works as well as one a kilometre across).
///
/// The tracer is iterative over a fixed-size stack per path (max_depth <= kMaxRaytraceDepth),
/// no heap allocation per ray. Thread-safe and deterministic. render() shades a tile's primary
/// rays through shade_many(), a wavefront: the tile's paths advance in rounds of one ray each,
/// every round's rays are intersected together (EmbreeScene::intersect_many: the direct spheres
/// vectorised in every round; meshes in Embree's 16-wide packets for the first kCoherentRounds,
/// the later, scattered rays one by one), the environment samples of the round's rough and lit
/// hits are drawn together (EnvironmentSampler::sample_many: their cache misses overlap) and the
/// map reads of escaping rays are batched over the tile (render/deferred_radiance.h). Each path
/// still pops its own stack depth first, so its terms come in the order a lone path makes them;
/// shade() is the wavefront of one ray and gives bit for bit shade_many()'s results.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/rng.h"
#include "envmap/environment/importance.h"
#include "envmap/material/rough_bsdf.h"
#include "envmap/scene/camera.h"
#include "envmap/render/deferred_radiance.h"
#include "envmap/render/options.h"
#include "envmap/render/render_profile.h"
#include "envmap/render/path_label.h"
#include "envmap/scene/scene.h"
#include "envmap/render/shaded_sample.h"

namespace envmap {

/// Branches of smaller weight (max RGB component) end by reading the map.
constexpr float kMinBranchWeight = 1e-3f;
/// Relative origin offset of secondary rays (see the top of the file).
constexpr float kRayOffset = 1e-4f;
/// Paths shade_many() keeps in flight at once (a 16 x 16 tile's primary rays).
constexpr std::size_t kWavefrontPaths = 256;
/// The rounds of a wavefront whose rays are intersected in 16-wide packets. The first secondary
/// rays of a tile's paths are coherent (neighbouring pixels' reflections and refractions);
/// later ones scatter, and Embree traverses a scattered packet slower than its rays one by one
/// (envmap-render, 512^2, 16 spp, 1 thread, least of 6: every round in packets made the glass
/// teapot 7 % slower than single rays, the glass sphere 8 % faster; with three rounds both are
/// 4-5 % faster than tracing one path at a time).
constexpr int kCoherentRounds = 3;

/// The radiance and classification of one traced ray.
struct TracedPath {
  Color color{0.0f};
  PathLabel label;
};

class RaytraceRenderer {
 public:
  /// For render(): primary rays from `camera` (its pixel spread angle starts the ray cones,
  /// its eye space drives texgen Sphere). Keeps references to its arguments, which must
  /// outlive it; builds the scene's exact Embree scene if needed. options.max_depth is used.
  RaytraceRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options);
  /// For capture and other tracers with no camera: `primary_spread` is the cone spread angle
  /// (radians) of the primary rays given to trace(); texgen Sphere uses the identity view.
  /// With `exclude_objects`, role=object geometry is invisible (the rays see only the
  /// environment geometry, for probe capture). Works for a scene with no (visible) objects.
  RaytraceRenderer(const Scene& scene, const RenderOptions& options, float primary_spread,
                   bool exclude_objects);
  ~RaytraceRenderer();
  RaytraceRenderer(const RaytraceRenderer&) = delete;
  RaytraceRenderer& operator=(const RaytraceRenderer&) = delete;

  /// The Embree scene primary rays are intersected with (the tile loop uses it).
  const EmbreeScene& accel() const { return *m_accel; }
  /// Shades one primary ray given its closest hit in accel() (nullopt = miss): the colour,
  /// the AOVs of the primary hit as the envmap mode (direction: the first reflected direction
  /// for Mirror, the transmitted one for Glass, the reflected one under TIR) and label/flags.
  /// With fresnel Sample, `key` names the random numbers (core/rng.h). shade_many() of one ray.
  ShadedSample shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey& key = {}) const;
  /// Traces a ray from scratch (intersects it first) whose cone starts with `spread_angle`
  /// (radians; width 0 at the origin); `key` as for shade(). Thread-safe, no allocation.
  TracedPath trace(const Ray& ray, float spread_angle, const SampleKey& key = {}) const;
  /// shade() of `count` primary rays (a tile's) into out[0 .. count), bit for bit the same: up to
  /// kWavefrontPaths paths are traced in rounds, each round's rays intersected together; the
  /// map reads of rays that escape are collected over all of them and done in batches
  /// (render/deferred_radiance.h), then added to each path's colour in the order the path made
  /// them. Thread-safe; allocates only once per thread (the paths in flight, at its first call).
  void shade_many(const Ray* rays, const std::optional<Hit>* hits, const SampleKey* keys, std::size_t count,
                  ShadedSample* out, RenderProfile* profile = nullptr) const;

 private:
  struct Frame;
  struct Path;
  struct Wavefront;
  // One path from its primary ray to its end, intersecting one ray at a time (trace(), and the
  // label of a rough primary hit), with no AOVs. `skeleton`: trace the specular skeleton of
  // path_label.h (rough materials as alpha 0), for that label only.
  TracedPath trace_from(const Ray& ray, const std::optional<Hit>& hit, float spread, const SampleKey& key,
                        bool skeleton) const;
  // A path's steps, which trace_from() and shade_many() drive: begin() starts it, the primary ray
  // in path.current (false: it missed, and the path has ended reading the map); step() shades
  // path.current with its hit, adding terms and pushing children; next_ray() pops the next ray
  // that needs its hit into path.current (false: the path has ended); finish() gives the colour
  // (if not deferred) and the label.
  bool begin(Path& path) const;
  // shade_many()'s primary miss without a Path: what begin() and finish() make of one, the same
  // bits (the map along the ray, label BACKGROUND).
  void escape_primary(const Ray& ray, DeferredRadiance& deferred, std::uint32_t slot, ShadedSample& out) const;
  bool next_ray(Path& path) const;
  void step(Path& path, const std::optional<Hit>& hit) const;
  TracedPath finish(Path& path) const;
  // Every term of a path's radiance goes through add() / escape(), in order (a deferred path's
  // sum must round as this one's). escape(): the map along a ray that leaves the scene
  // (MIS-weighted if a rough BSDF sampled it), times `scale`; reads that stand for rays not
  // traced (culled or cut by max_depth) pass 1, leaving out radiance_scale: they assume the ray
  // escapes, which takes it back through the interfaces it is inside of. push(): a child ray,
  // traced later or, below the weight threshold, the map now.
  void add(Path& path, const Color& c) const;
  void escape(Path& path, const Frame& frame, float scale = 1.0f) const;
  // The map along `direction` (cone `spread`) times `factor` (then * mis if weighted): escape()'s
  // term, and a next-event estimate's.
  void add_map(Path& path, const Color& factor, const Vec3& direction, float spread, bool weighted, float mis) const;
  void push(Path& path, const Frame& child) const;
  // What rough_hit() (render/raytrace_rough.cpp) returns: the next-event estimate, if it counts
  // (light_weight times the map along light_direction), and the BSDF-sampled child ray, if any
  // (its weight and density, for MIS where it escapes).
  struct RoughChild {
    bool lit = false;
    Vec3 light_direction{0.0f};
    Color light_weight{0.0f};
    bool continues = false;
    Ray ray;
    Color weight{0.0f};
    float pdf = 0.0f;
    bool transmitted = false;
  };
  /// The step at a rough surface; `transmission_scale` the radiance factor of a transmission
  /// there (transmission_scale() in the .cpp: (n1/n2)^2 for RoughGlass); `light` the
  /// environment sample of rough_step() if drawn already (shade_many() draws a round's at once).
  RoughChild rough_hit(const RoughBsdf& bsdf, const Vec3& wo, const Vec3& position, const Vec3& facing_ng,
                       float offset, float transmission_scale, int depth, const SampleKey& key,
                       const EnvironmentSampler::Sample* light) const;
  // Whether shading a hit on `object` draws an environment sample (rough_hit()).
  bool draws_light(const SceneObject& object) const;
  std::optional<Hit> intersect(const Ray& ray) const;
  // The index in the scene's objects of the object a hit in accel() is on.
  std::uint32_t object_index(const Hit& hit) const;
  Color environment(const Vec3& direction, float cone_angle) const;

  const Scene& m_scene;
  const RenderOptions& m_options;
  int m_max_depth;     // options.max_depth, 1 with environment_at_infinity
  bool m_label_rough;  // label/flags AOVs asked for: classify rough primary hits by their skeleton
  Mat4 m_eye_from_world{1.0f};
  float m_spread;
  std::unique_ptr<EmbreeScene> m_own_accel;         // exclude_objects / empty scenes
  std::vector<std::uint32_t> m_object_of_geometry;  // Embree id -> object id (empty: the same)
  const EmbreeScene* m_accel = nullptr;
  std::shared_ptr<const EnvironmentSampler> m_env_sampler;  // scenes with rough materials
};

}  // namespace envmap
