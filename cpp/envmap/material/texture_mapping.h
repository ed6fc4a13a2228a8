#pragma once
/// Surface texture mappings (the report's "S-mappings"): object-space position (and, for the
/// cubic mapping, normal) -> texture coordinates (u, v). Object space is right-handed with the
/// mapping's axis along +z through the origin; transform points into that frame first.
/// Texture coordinates follow the Phong texture lookup: u to the right, v up, both in [0, 1]
/// over the mapped range (points outside it give values outside [0, 1]; the texture's address
/// mode decides what they show).
///
/// Angles, all in radians:
///   theta = atan2(y, x), the azimuth about +z, wrapped to [0, 2 pi) (theta = 0 on +x, pi/2 on +y);
///   phi   = atan2(sqrt(x^2 + y^2), z), the polar angle from +z, in [0, pi].
/// On the z axis theta = 0; at the origin theta = phi = 0.

#include "envmap/core/types.h"

namespace envmap {

/// Cylinder about the z axis: u = theta / (2 pi) in [0, 1), v = (z - z_min) / height.
/// The seam u = 0 is the half-plane y = 0, x > 0; u grows counter-clockwise seen from +z.
struct CylindricalMapping {
  float z_min = 0.0f;   ///< object-space z where v = 0 (e.g. the bottom of the bounding box)
  float height = 1.0f;  ///< object-space length mapped to v in [0, 1]; > 0
};

/// A sphere about the origin, whole or in part: the report's partial-sphere parametrisation
///   u = (theta' - theta_min) / (theta_max - theta_min),   v = (phi - phi_min) / (phi_max - phi_min),
/// where theta' is theta moved by whole turns into [theta_min, theta_min + 2 pi) (so a range may
/// straddle the seam, e.g. theta_min = -pi/4). The defaults are the full sphere,
///   u = theta / (2 pi), v = phi / pi   (v = 0 at the +z pole, 1 at the -z pole).
/// Requires theta_min < theta_max <= theta_min + 2 pi and 0 <= phi_min < phi_max <= pi.
struct SphericalMapping {
  float theta_min = 0.0f;
  float theta_max = 2.0f * kPi;
  float phi_min = 0.0f;
  float phi_max = kPi;
};

/// Planar projection onto the face of a box selected by the dominant axis of the normal.
/// The position is first mapped to q = (p - lower) / (upper - lower) in [0, 1]^3 (an axis with
/// upper == lower maps to 0.5). Faces are numbered as cube-map faces; each is seen from outside
/// with z up for the side faces and y up for the caps, so no face is mirrored:
///   face 0 +X: (u, v) = (q.y,     q.z)     face 1 -X: (u, v) = (1 - q.y, q.z)
///   face 2 +Y: (u, v) = (1 - q.x, q.z)     face 3 -Y: (u, v) = (q.x,     q.z)
///   face 4 +Z: (u, v) = (q.x,     q.y)     face 5 -Z: (u, v) = (1 - q.x, q.y)
/// Ties between |n.x|, |n.y|, |n.z| go to z, then y, then x (as cube-map face selection);
/// the sign picks the face, with 0 counting as + (so a zero normal gives +Z).
struct CubicMapping {
  Vec3 lower{0.0f};  ///< the object's bounding box
  Vec3 upper{1.0f};  ///< >= lower componentwise
};

/// Throw InvalidArgument, naming the field and its value, unless the parameters are finite and
/// in the domains documented above.
void validate(const CylindricalMapping& mapping);
void validate(const SphericalMapping& mapping);
void validate(const CubicMapping& mapping);

/// (u, v) of the cylindrical mapping at object-space `position`.
Vec2 cylindrical_uv(const Vec3& position, const CylindricalMapping& mapping);

/// (u, v) of the spherical mapping at object-space `position` (full sphere by default).
Vec2 spherical_uv(const Vec3& position, const SphericalMapping& mapping = {});

/// The cube face (0..5 = +X, -X, +Y, -Y, +Z, -Z) the cubic mapping uses for `normal`.
int cubic_face(const Vec3& normal);

/// (u, v) of the cubic mapping at object-space `position` with surface `normal` (any length).
Vec2 cubic_uv(const Vec3& position, const Vec3& normal, const CubicMapping& mapping);

}  // namespace envmap
