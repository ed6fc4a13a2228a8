#pragma once
/// Spherical-harmonic irradiance (Ramamoorthi & Hanrahan 2001, "An Efficient Representation
/// for Irradiance Environment Maps"): the radiance of an environment map projected onto the
/// real spherical harmonics of bands l <= order (order 0..2; order 2 = the 9 coefficients of
/// "SH9"), and the irradiance E(n) = sum_l A_l w_l sum_m L_lm Y_lm(n) of the clamped-cosine lobe.
///
/// BASIS (orthonormal on the sphere, no Condon-Shortley sign; world axes x, y, z of the
/// conventions: y up, the lat-long centre +z), index k = l (l + 1) + m:
///   k 0  Y00  = 1/(2 sqrt(pi))                  k 4  Y2-2 = sqrt(15/(4 pi)) x y
///   k 1  Y1-1 = sqrt(3/(4 pi)) y                k 5  Y2-1 = sqrt(15/(4 pi)) y z
///   k 2  Y10  = sqrt(3/(4 pi)) z                k 6  Y20  = sqrt(5/(16 pi)) (3 z^2 - 1)
///   k 3  Y11  = sqrt(3/(4 pi)) x                k 7  Y21  = sqrt(15/(4 pi)) x z
///                                               k 8  Y22  = sqrt(15/(16 pi)) (x^2 - y^2)
/// L_lm = integral of L(w) Y_lm(w) dw over the sphere (w in world space: to_world applied, and
/// scale). The cosine-lobe constants are A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
///
/// PROJECTION: lat-long and cube maps are integrated over their texels, each texel's radiance
/// being constant over it. Lat-long: the basis integrated exactly over each texel (closed forms
/// in theta and phi; the texel's solid angle is (2 pi / W)(cos theta_0 - cos theta_1)). Cube:
/// the basis at the texel's centre direction times its exact solid angle (the atan formula of
/// the face's area element).
/// Flat maps (sphere, angular, fisheye, dual fisheye) are integrated by a cube quadrature of
/// H x H texels per face, H the image height (~8 directions per texel of an angular map), each
/// reading the map's nearest texel, which honours their rims, clamping and mirroring exactly as
/// lookups do. Sums run in double; rows are split into
/// fixed chunks whose partial sums are added in chunk order, so the result is bit-identical
/// for any thread count. Maps with 1 or 2 channels read as grey; a fourth channel is ignored.
///
/// WINDOWING (against ringing of the truncated series): w_l = 1 ("none"),
/// (1 + cos(pi l / (order + 1))) / 2 ("hanning"), or sinc(l / (order + 1)) ("lanczos", the
/// Lanczos sigma factor). Windowing trades ringing for blur; docs/glossy.md measures it.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/environment/cube_map.h"
#include "envmap/environment/environment_map.h"

namespace envmap {

enum class ShWindow { None, Hanning, Lanczos };
inline constexpr NameTable<ShWindow, 3> kShWindowNames{
    "SH window",
    {{{"none", ShWindow::None}, {"hanning", ShWindow::Hanning}, {"lanczos", ShWindow::Lanczos}}}};

/// Highest band supported.
constexpr int kMaxShOrder = 2;

/// RGB coefficients, (order + 1)^2 of them in the index order above.
using ShCoeffs = std::vector<std::array<double, 3>>;

/// (order + 1)^2; throws InvalidArgument naming "order" unless 0 <= order <= kMaxShOrder.
int sh_coefficient_count(int order);
/// The order whose coefficient count is `count` (1, 4 or 9); throws InvalidArgument otherwise.
int sh_order_of_count(std::size_t count);

/// The basis at unit direction d: y[k] for k < (order + 1)^2.
void sh_basis(const DVec3& d, int order, double* y);

/// A_l of the clamped cosine (pi, 2 pi / 3, pi / 4 for l = 0, 1, 2).
double sh_cosine_lobe(int l);
/// w_l of `window` for a series of bands 0..order.
double sh_window_weight(ShWindow window, int l, int order);

/// The radiance of `map` projected onto bands 0..order, in world space (see the top).
/// `threads` as parallel_for (0 = all).
ShCoeffs sh_project(const EnvironmentMap& map, int order = 2, int threads = 0);

/// sh_project(map, 2) of `map`, computed on first request and shared while the map lives (a
/// small thread-safe cache keyed by the map object, as environment_sampler()): the SH9
/// irradiance the envmap and fixed-function modes light Diffuse / Phong with.
std::shared_ptr<const ShCoeffs> sh_projection(const std::shared_ptr<const EnvironmentMap>& map);

/// `coeffs` (map space) re-expressed for the map rotated by world_from_map:
/// result(d) = coeffs(world_from_map^T d) for every direction d.
ShCoeffs sh_rotate(const ShCoeffs& coeffs, const glm::dmat3& world_from_map);

/// Irradiance E(n) at unit normal n from radiance coefficients.
std::array<double, 3> sh_irradiance_at(const ShCoeffs& coeffs, const DVec3& n,
                                       ShWindow window = ShWindow::None);

/// An RGB cube map of `size` whose texel at direction n holds E(n) (not E / pi).
std::shared_ptr<CubeMap> sh_irradiance_cube(const ShCoeffs& coeffs, int size,
                                            ShWindow window = ShWindow::None, int threads = 0);

}  // namespace envmap
