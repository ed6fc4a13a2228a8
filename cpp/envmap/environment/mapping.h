#pragma once
/// Direction <-> texture coordinates for every environment-map layout. Each convention is
/// written here once; everything else (sampling, conversion, files, Python) calls these.
///
/// World space is right-handed, y up. Directions need not be unit length (they are normalised
/// where it matters) but must be non-zero and finite; callers validate.
/// Image pixel (i, j): column i from the left, row j from the top; pixel centres at +0.5.
///
/// LATITUDE-LONGITUDE (Blinn-Newell; as OpenImageIO environment(), Mitsuba 3, py360convert)
///   u = 0.5 + atan2(-d.x, d.z) / (2 pi)          in [0, 1)  (1 wraps to 0)
///   v = acos(d.y) / pi                            in [0, 1]  (computed as
///       atan2(sqrt(x^2 + z^2), y) / pi: the same for unit d, exact near the poles, any |d|)
///   inverse d = (sin 2pi u * sin pi v,  cos pi v,  -cos 2pi u * sin pi v)
///   Image centre (u, v) = (0.5, 0.5) is +z, left and right edges are -z, u = 0.25 is +x,
///   u = 0.75 is -x, the top row is +y. Texel (i, j) of a W x H image sits at
///   u = (i + 0.5) / W, v = (j + 0.5) / H. u wraps; v clamps.
///
/// CUBE (the OpenGL specification's cube-map table). Faces 0..5 = +X, -X, +Y, -Y, +Z, -Z.
///   The major axis ma is the component of largest magnitude; ties break z before y before x
///   (as Mesa's llvmpipe): |z| >= |y| and |z| >= |x| -> Z face, else |y| >= |x| -> Y, else X;
///   the face sign is the sign of that component. Then s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2:
///       face  ma   sc   tc          face  ma   sc   tc
///       +X    +x   -z   -y          -X    -x   +z   -y
///       +Y    +y   +x   +z          -Y    -y   +x   -z
///       +Z    +z   +x   -y          -Z    -z   -x   -y
///   Face images are N x N, row 0 is t = 0 (OpenGL receives them top-down); texel (i, j) sits at
///   s = (i + 0.5)/N, t = (j + 0.5)/N. Unfolded, with each face image placed as stored
///   (unflipped), the edges meet; this is the horizontal cross of the file layouts:
///
///                 +----+
///                 | +Y |            top row of +Z is +y; +Y's bottom row is z = +1
///            +----+----+----+----+
///            | -X | +Z | +X | -Z |  left to right the middle row turns through -x,+z,+x,-z
///            +----+----+----+----+
///                 | -Y |            -Y's top row is z = +1
///                 +----+
///
///   Seen from INSIDE the cube in this right-handed world, every face appears mirrored
///   left-right (OpenGL cube maps are left-handed): looking down +z with y up, +x is to the
///   LEFT, yet +Z's column s = 1 is +x. We keep OpenGL's faces bit-for-bit; loaders take a
///   `mirror` option for faces authored as seen from inside (cmgen, py360convert).
///
/// SPHERE MAP (OpenGL GL_SPHERE_MAP), in eye space (viewer at the origin looking down -z,
///   y up). For a reflected eye-space direction r:
///       m = 2 sqrt(r.x^2 + r.y^2 + (r.z + 1)^2),   s = r.x/m + 0.5,   t = r.y/m + 0.5
///   (r = (0,0,1), back towards the viewer, is the centre; r -> (0,0,-1) is the rim).
///   Inverse: x = 2s - 1, y = 2t - 1, rho^2 = x^2 + y^2 (clamped to 1, so points outside the
///   disk read the rim, which is the single direction -z), n_z = sqrt(1 - rho^2):
///       r = (2 x n_z, 2 y n_z, 1 - 2 rho^2)          (r = u - 2 n (n.u) for u = (0,0,-1))
///   Images are stored like a photograph of a mirror ball: t = 1 at the TOP row, so texel
///   (i, j) of an S x S image sits at s = (i + 0.5)/S, t = 1 - (j + 0.5)/S.
///   The map is view-dependent: a SphereMap holds eye_from_world (a rotation); world direction
///   d reads at spheremap_st(eye_from_world * d).
///
/// ANGULAR MAP (Debevec's light-probe angular map; what OpenImageIO's `maketx --lightprobe`
///   reads): the photograph of a mirror ball taken by a camera looking down -z with y up,
///   remapped so that the distance from the centre is proportional to the angle. The centre is
///   +z (behind the camera, reflected straight back), the rim is -z, right is +x, up is +y:
///       r = acos(d.z) / (pi sqrt(d.x^2 + d.y^2)),   (x, y) = (d.x r, d.y r) in the unit disk,
///       s = (x + 1)/2, t = (y + 1)/2
///   Inverse: rho = sqrt(x^2 + y^2) (clamped to 1), phi = pi rho:
///       d = (sin phi x/rho, sin phi y/rho, cos phi)
///   Stored like a photograph (t = 1 at the top row), like the sphere map.
///
/// FISHEYE (equidistant: the distance from the centre is proportional to the angle from the
///   lens axis, r = theta / (fov/2), r = 1 at the image circle). A lens looking along +z (the
///   lat-long centre) with y up, its image seen as the camera took it: right is -x, up is +y.
///   With (a, b, c) = (-d.x, d.y, d.z): theta = atan2(sqrt(a^2 + b^2), c),
///       s = (1 + r a/sqrt(a^2 + b^2))/2,  t = (1 + r b/sqrt(a^2 + b^2))/2   (photo rows)
///   A single fisheye covers what its field of view holds; directions beyond it are completed
///   by mirroring (Haeberli & Segal 1993): d is read as its reflection in the lens plane,
///   (a, b, |c|), so a 180-degree photograph gives a full sphere.
/// DUAL FISHEYE (two equidistant fisheye circles side by side in a 2N x N image, as 360 cameras
///   record them): the left circle is the lens looking along +z, as above; the right circle the
///   lens looking along -z, with (a, b, c) = (d.x, d.y, -d.z). Each lens has the same field of
///   view (often 190-200 degrees, so the circles overlap the other hemisphere); a direction is
///   read from the lens whose axis is nearer (c >= 0 of the front lens: the left circle).
///
/// TEXEL ANGLES (radians; trilinear's lod = log2(cone_angle / texel angle), see sampling.h):
///   lat-long 2 pi / W (a texel's height, = its width at the equator; see lat_long_map.h);
///   cube: the square root of the texel's solid angle, (2/N) / (1 + sc^2 + tc^2)^(3/4) with
///   sc, tc in [-1, 1] (2/N at a face centre, shrinking to (2/N)/3^(3/4) at the corners);
///   sphere map: 4/S everywhere (the sphere map is equal-area: every texel is 16/S^2 sr).

#include <cmath>

#include "envmap/core/types.h"

namespace envmap {

template <typename T>
using TVec2 = glm::vec<2, T, glm::defaultp>;
template <typename T>
using TVec3 = glm::vec<3, T, glm::defaultp>;

enum CubeFace : int { kPosX = 0, kNegX = 1, kPosY = 2, kNegY = 3, kPosZ = 4, kNegZ = 5 };

/// File-name tags of the faces in face order: posx, negx, posy, negy, posz, negz.
constexpr const char* kCubeFaceTags[6] = {"posx", "negx", "posy", "negy", "posz", "negz"};
/// Display names: +X, -X, +Y, -Y, +Z, -Z.
constexpr const char* kCubeFaceNames[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

// ---- latitude-longitude ----

/// (u, v) of direction d; u in [0, 1), v in [0, 1].
template <typename T>
inline TVec2<T> latlong_uv(const TVec3<T>& d) {
  const T two_pi = T(2) * kPiT<T>;
  T u = T(0.5) + std::atan2(-d.x, d.z) / two_pi;
  if (u >= T(1)) u -= T(1);
  const T v = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y) / kPiT<T>;
  return {u, v};
}

/// Unit direction of (u, v) (any real u; v in [0, 1]).
template <typename T>
inline TVec3<T> latlong_dir(const TVec2<T>& uv) {
  const T phi = T(2) * kPiT<T> * uv.x, theta = kPiT<T> * uv.y;
  const T sin_theta = std::sin(theta);
  return {std::sin(phi) * sin_theta, std::cos(theta), -std::cos(phi) * sin_theta};
}

// ---- cube ----

template <typename T>
struct CubeCoord {
  int face;     ///< 0..5 = +X, -X, +Y, -Y, +Z, -Z
  TVec2<T> st;  ///< (s, t) in [0, 1]^2
};

/// The face the major axis of d selects (ties: z before y before x).
template <typename T>
inline int cube_face(const TVec3<T>& d) {
  const T ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  if (az >= ay && az >= ax) return d.z < T(0) ? kNegZ : kPosZ;
  if (ay >= ax) return d.y < T(0) ? kNegY : kPosY;
  return d.x < T(0) ? kNegX : kPosX;
}

/// (sc, tc, |ma|) of d on `face` per the OpenGL table (d need not select that face).
template <typename T>
inline TVec3<T> cube_face_sc_tc_ma(int face, const TVec3<T>& d) {
  switch (face) {
    case kPosX:
      return {-d.z, -d.y, d.x};
    case kNegX:
      return {d.z, -d.y, -d.x};
    case kPosY:
      return {d.x, d.z, d.y};
    case kNegY:
      return {d.x, -d.z, -d.y};
    case kPosZ:
      return {d.x, -d.y, d.z};
    default:
      return {-d.x, -d.y, -d.z};
  }
}

/// Face and (s, t) of direction d.
template <typename T>
inline CubeCoord<T> cube_face_uv(const TVec3<T>& d) {
  const int face = cube_face(d);
  const TVec3<T> c = cube_face_sc_tc_ma(face, d);
  // Division (not a reciprocal times): |sc| <= |ma| then gives |sc / ma| <= 1 exactly.
  return {face, {(c.x / c.z + T(1)) * T(0.5), (c.y / c.z + T(1)) * T(0.5)}};
}

/// The point of the cube [-1, 1]^3 at (s, t) on `face` (any real s, t: values outside [0, 1]
/// extend the face's plane). Not normalised; the major-axis component is +-1.
template <typename T>
inline TVec3<T> cube_point(int face, const TVec2<T>& st) {
  const T sc = T(2) * st.x - T(1), tc = T(2) * st.y - T(1);
  switch (face) {
    case kPosX:
      return {T(1), -tc, -sc};
    case kNegX:
      return {T(-1), -tc, sc};
    case kPosY:
      return {sc, T(1), tc};
    case kNegY:
      return {sc, T(-1), -tc};
    case kPosZ:
      return {sc, -tc, T(1)};
    default:
      return {-sc, -tc, T(-1)};
  }
}

/// Unit direction of (s, t) on `face`.
template <typename T>
inline TVec3<T> cube_dir(int face, const TVec2<T>& st) {
  return glm::normalize(cube_point(face, st));
}

/// Square root of the solid angle of a texel of an N x N face at (sc, tc) (see the top).
template <typename T>
inline T cube_texel_angle(int n, T sc, T tc) {
  const T q = std::sqrt(std::sqrt(T(1) + sc * sc + tc * tc));  // q^3 = (1 + sc^2 + tc^2)^(3/4)
  return (T(2) / T(n)) / (q * q * q);
}

// ---- sphere map ----

/// (s, t) of eye-space direction r. The map is singular at r = (0, 0, -1), which is the whole
/// rim; exactly there this returns the rim point (1, 0.5).
template <typename T>
inline TVec2<T> spheremap_st(const TVec3<T>& r_in) {
  const TVec3<T> r = glm::normalize(r_in);
  const T zp1 = r.z + T(1);
  T m = T(2) * std::sqrt(r.x * r.x + r.y * r.y + zp1 * zp1);
  if (!(m > T(0))) return {T(1), T(0.5)};  // exactly -z: any rim point; pick s = 1
  return {r.x / m + T(0.5), r.y / m + T(0.5)};
}

/// Unit eye-space direction of (s, t); points outside the unit disk read the rim (-z).
template <typename T>
inline TVec3<T> spheremap_dir(const TVec2<T>& st) {
  const T x = T(2) * st.x - T(1), y = T(2) * st.y - T(1);
  T rho2 = x * x + y * y;
  if (rho2 >= T(1)) return {T(0), T(0), T(-1)};
  const T nz = std::sqrt(T(1) - rho2);
  return {T(2) * x * nz, T(2) * y * nz, T(1) - T(2) * rho2};
}

// ---- angular map (light probe) ----

/// (s, t) of direction d in the angular map (photo convention: t = 1 at the top). -z, the rim,
/// returns (1, 0.5).
template <typename T>
inline TVec2<T> angular_st(const TVec3<T>& d_in) {
  const TVec3<T> d = glm::normalize(d_in);
  const T rho = std::sqrt(d.x * d.x + d.y * d.y);
  if (!(rho > T(0))) return d.z >= T(0) ? TVec2<T>(T(0.5), T(0.5)) : TVec2<T>(T(1), T(0.5));
  // atan2 instead of acos(d.z): accurate near the centre, where acos loses half its digits.
  const T r = std::atan2(rho, d.z) / (kPiT<T> * rho);
  return {(d.x * r + T(1)) * T(0.5), (d.y * r + T(1)) * T(0.5)};
}

/// Unit direction of (s, t) in the angular map; points outside the unit disk read the rim (-z).
template <typename T>
inline TVec3<T> angular_dir(const TVec2<T>& st) {
  const T x = T(2) * st.x - T(1), y = T(2) * st.y - T(1);
  const T rho = std::sqrt(x * x + y * y);
  if (rho >= T(1)) return {T(0), T(0), T(-1)};
  if (!(rho > T(0))) return {T(0), T(0), T(1)};
  const T phi = kPiT<T> * rho;
  const T k = std::sin(phi) / rho;
  return {x * k, y * k, std::cos(phi)};
}

// ---- equidistant fisheye ----

/// (s, t) in the image of an equidistant fisheye lens of full field of view `fov` (radians)
/// looking along +z (`front`) or -z, photo convention. Directions outside the field of view
/// give r > 1 (outside the image circle); the caller decides what that means.
template <typename T>
inline TVec2<T> fisheye_st(const TVec3<T>& d, T fov, bool front = true) {
  const T a = front ? -d.x : d.x, b = d.y, c = front ? d.z : -d.z;
  const T rho = std::sqrt(a * a + b * b);
  if (!(rho > T(0))) return c >= T(0) ? TVec2<T>(T(0.5), T(0.5)) : TVec2<T>(T(0.5) + T(kPiT<T> / fov), T(0.5));
  const T r = std::atan2(rho, c) / (T(0.5) * fov);
  return {(T(1) + r * a / rho) * T(0.5), (T(1) + r * b / rho) * T(0.5)};
}

/// Unit direction of (s, t) in the fisheye image (any point: r > 1 gives angles beyond fov/2).
template <typename T>
inline TVec3<T> fisheye_dir(const TVec2<T>& st, T fov, bool front = true) {
  const T x = T(2) * st.x - T(1), y = T(2) * st.y - T(1);
  const T rho = std::sqrt(x * x + y * y);
  const T theta = rho * T(0.5) * fov;
  const T k = rho > T(0) ? std::sin(theta) / rho : T(0.5) * fov;
  const T a = x * k, b = y * k, c = std::cos(theta);
  return front ? TVec3<T>(-a, b, c) : TVec3<T>(a, b, -c);
}

}  // namespace envmap
