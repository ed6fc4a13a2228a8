#pragma once
/// The Utah teapot: Martin Newell's 32 bicubic Bézier patches over 306 control points (1975),
/// reproduced from the classic data set (body, lid and bottom only — no saucer, cup or spoon).
///
/// Native data: z up, the spout toward +x, the handle toward −x, the base at z = 0; bounding
/// box of the surface x ∈ [−3, 3.434], y ∈ [−2, 2], z ∈ [0, 3.15] (the control net reaches
/// x = 3.525 past the spout tip). The classic teapot is not a closed solid: a thin ring gap
/// separates the lid (r = 1.3) from the rim (r = 1.4) at z = 2.4, the spout is open at its tip,
/// and handle and spout end inside the body.
///
/// make_teapot() rotates the data to y up ((x, y, z) -> (x, z, −y), so spout +x, lid +y, base at
/// y = 0), keeping the native units (height 3.15).

#include <array>
#include <cstdint>
#include <vector>

#include "envmap/core/types.h"
#include "envmap/geometry/mesh.h"

namespace envmap {

/// Which part of the teapot a patch belongs to (patch order: 4 rim, 8 body, 4 handle, 4 spout,
/// 8 lid, 4 bottom).
enum class TeapotPart : std::uint8_t { Rim, Body, Handle, Spout, Lid, Bottom };

constexpr int kTeapotPatchCount = 32;
constexpr int kTeapotControlPointCount = 306;

/// The 306 control points in the native z-up frame.
const std::array<Vec3, kTeapotControlPointCount>& teapot_control_points();
/// The 32 patches, 16 zero-based control-point indices each, row-major: index 4 i + j is the
/// control point of row i (parameter u) and column j (parameter v).
const std::array<std::array<int, 16>, kTeapotPatchCount>& teapot_patches();
/// The part patch `patch` (0..31) belongs to.
TeapotPart teapot_part(int patch);

/// The teapot tessellated into level x level quads per patch (level >= 1; 64·level² triangles
/// less the zero-area ones at the lid and bottom poles, which are dropped (level 1 also drops
/// the spout tip's, whose corners are collinear): level 13 gives
/// 10,712 triangles, level 40 gives 102,080). y up (see above). Triangles wind counter-clockwise
/// seen from outside. Normals come from the Bézier derivatives (at the poles, where ∂P/∂v
/// vanishes, from ∂P/∂u × ∂²P/∂u∂v), averaged over coincident vertices of adjoining patches.
/// Vertices are welded by position (positions closer than 1e-6 are snapped to one value, so
/// adjoining patches share exact positions: no cracks) and merged when their uvs also agree;
/// uvs are the per-patch Bézier parameters (u, v) ∈ [0, 1]², as glutSolidTeapot's.
/// If `triangle_patch` is given it receives, per triangle, the index of its patch.
Mesh make_teapot(int level = 10, std::vector<std::uint8_t>* triangle_patch = nullptr);

}  // namespace envmap
