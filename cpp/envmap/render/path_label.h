#pragma once
/// Path labels and flags (docs/compare.md): which assumption of environment mapping the
/// true (raytraced) light path of a pixel breaks. The raytrace renderer classifies every path
/// as it traces it; they come out as the `label` and `flags` AOVs of a raytrace render
/// (options.h), always of the pixel-centre ray (deterministic, whatever spp).
///
/// CLASSIFICATION RULES. Let A be the object the primary ray hits first.
///   - The primary ray hits no role=object geometry (it misses, or hits environment geometry
///     first): BACKGROUND, flags 0.
///   - A is Diffuse or Phong and the environment map is not black: IRRADIANCE, flags its bit —
///     the envmap mode lights it by the map's SH9 irradiance (truncated, unoccluded), the ray
///     tracer by the map itself through the Lambert lobe with shadow rays and inter-reflection;
///     the two agree only where SH9 is exact and nothing occludes (render/raytrace_renderer.h).
///   - A is otherwise not specular (Emissive; Diffuse, Phong under a black map): AGREE,
///     flags 0 — both modes shade it directly. (The raytrace mode casts a shadow ray to the
///     point light the envmap mode does not; that difference is not labelled.)
///   - A is a RoughMirror or RoughGlass with alpha > 0: labelled by its SPECULAR SKELETON, the
///     path the pixel-centre ray would take if every RoughMirror / RoughGlass had alpha 0
///     (exactly a Mirror / Glass: material/shading.h), classified by the rules below; then
///     LOBE: if that label is AGREE (the skeleton's dominant branch escapes with no event) it
///     becomes LOBE — the envmap mode's treatment of the lobe (one filtered lookup about R under
///     N = V = R, or the split sum) is the only assumption broken; any other label (SELF,
///     INTER, PARALLAX, ...) stays. Either way the flags are the skeleton's plus LOBE's bit.
///     (The colour is still the sampled rough path's; only the classification is the
///     skeleton's, so it is deterministic whatever the samples.)
///   - A is a Mirror or Glass (or a RoughMirror / RoughGlass of alpha 0): the path is followed
///     through every branch. Each later hit of a
///     branch is an EVENT, classified by where the ray travels before the hit:
///       outside every object (A's reflected branch, or any ray after it left a glass):
///         hits the object it leaves (for the first bounce: A) -> SELF, another role=object
///         object -> INTER (so A -> B -> A is INTER twice), environment geometry ->
///         PARALLAX; nothing -> no event (the ray escapes to the map; for A's first
///         reflection this is exactly what environment mapping assumes: AGREE);
///       inside a glass object G (transmitted into G's interior; which object a ray travels
///       in is tracked one level deep, as raytrace_renderer.h says: a ray that enters B
///       from inside A travels in B, and out of B in nothing):
///         reaches G's surface again -> REFRACTION (the second interface the map ignores),
///         and if that interface totally reflects -> TIR as well (the event's code is then
///         TIR); hits another role=object object -> INTER, environment geometry -> PARALLAX.
///     A path has at most max_depth interactions (the primary hit is the first). The ray that
///     leaves the last one is still intersected: if it hits something the path is CUT — that
///     hit's event as above, then DEPTH — and it reads the environment map in its direction.
///     (A cut ray that escapes anyway is no DEPTH event: reading the map there is exact.)
///     Branches of weight < 1e-3 (max RGB component of the product of tints and Fresnel
///     factors) are not traced, read the map, and take part in no classification.
///     A Diffuse / Phong hit is an event as above, but the path it continues along (its
///     environment lighting, render/raytrace_renderer.h) classifies nothing further: the
///     assumption broken is that hit's (a mirror reflecting a diffuse wall: PARALLAX).
///   - LABEL: the code of the first event along the DOMINANT branch (at each glass split the
///     child of larger weight, ties to the reflected one), AGREE if it has none.
///   - FLAGS: bit (1 << code) of every event on every branch of weight >= 1e-3, at any depth
///     (so light that leaves a glass sphere and then hits a wall sets REFRACTION | PARALLAX).
///     Only the bits of SELF..DEPTH, IRRADIANCE and LOBE are ever set by the raytrace renderer.
///     BACKGROUND pixels and other non-specular object
///     pixels have flags 0; an AGREE label may carry flags of non-dominant branches (a glass
///     seen at grazing incidence: the reflection dominates and escapes, the transmitted part
///     sets REFRACTION).
/// TIR is only an event at an interface left from the inside; TIR at the primary hit (glass of
/// ior < 1 seen from outside) is what the envmap mode does too (all reflected).
///
/// PROXY is never set by the raytrace renderer: the comparison sets it (compare/proxy_check.h)
/// where the envmap mode reads a parallax-corrected probe whose proxy disagrees with the
/// scene along the primary hit's reflected ray. It replaces AGREE and PARALLAX labels, and
/// its bit is added to the flags of every pixel it concerns.

#include <cstdint>
#include <string>

#include "envmap/core/name_table.h"

namespace envmap {

/// The codes of docs/compare.md (stable: files and Python use the numbers).
enum class Label : std::uint8_t {
  Background = 0,  ///< no role=object geometry hit by the primary ray
  Agree = 1,       ///< the true path escapes to the map after the same first bounce
  Self = 2,        ///< a secondary ray hits the same object (self-reflection / occlusion)
  Inter = 3,       ///< it hits another object
  Parallax = 4,    ///< it hits local environment geometry (the map is not at infinity)
  Refraction = 5,  ///< a transmitted ray meets a second interface
  Tir = 6,         ///< total internal reflection at a second interface
  Depth = 7,       ///< the true path was cut by max_depth
  Proxy = 8,       ///< a probe lookup's parallax proxy disagrees with the scene (compare/proxy_check.h)
  Irradiance = 9,  ///< a Diffuse / Phong object lit by a non-black map: SH9 truncation and visibility
  Lobe = 10,       ///< a rough primary hit whose smooth skeleton agrees: only the lobe's filtering differs
};
constexpr int kLabelCount = 11;
/// Names in code order (Python's envmap.Label and stats.json use them, upper-cased there).
inline constexpr NameTable<Label, kLabelCount> kLabelNames{"path label",
                                                           {{{"background", Label::Background},
                                                             {"agree", Label::Agree},
                                                             {"self", Label::Self},
                                                             {"inter", Label::Inter},
                                                             {"parallax", Label::Parallax},
                                                             {"refraction", Label::Refraction},
                                                             {"tir", Label::Tir},
                                                             {"depth", Label::Depth},
                                                             {"proxy", Label::Proxy},
                                                             {"irradiance", Label::Irradiance},
                                                             {"lobe", Label::Lobe}}}};

/// The flag bit of a label: 1 << code.
constexpr std::uint32_t label_bit(Label label) { return 1u << unsigned(label); }

/// kLabelNames.name / .parse.
inline const char* label_name(Label label) { return kLabelNames.name(label); }
inline Label parse_label(const std::string& name) { return kLabelNames.parse(name); }

/// The classification of one pixel's true path.
struct PathLabel {
  Label label = Label::Background;
  std::uint32_t flags = 0;  ///< OR of label_bit() of every event (see the rules above)
};

}  // namespace envmap
