#pragma once
/// The split-sum DFG table (Karis 2013, "Real Shading in Unreal Engine 4"; Filament's DFG) of
/// the GGX conductor of microfacet.h (height-correlated Smith G2). With Schlick's Fresnel
/// F = F0 + (1 - F0) Fc, Fc = (1 - v.h)^5, the directional albedo splits into
///   albedo(n.v, alpha; F0) = F0 * scale + bias,
///   scale = integral over the upper hemisphere of (1 - Fc) D(h) G2(v, l) / (4 n.v) dw_l,
///   bias  = integral over the upper hemisphere of      Fc  D(h) G2(v, l) / (4 n.v) dw_l,
/// h = normalize(v + l) (the BRDF D G2 F / (4 n.v n.l) times n.l). F0 = 1 gives the
/// single-scattering albedo scale + bias.
///
/// QUADRATURE (deterministic, no random numbers): l = reflect(v, m) with m from
/// sample_visible_normal(v, alpha, u1, u2); the integrand over the VNDF's density is
/// G2(v, l) / G1(v) times (1 - Fc) or Fc, zero where l.z <= 0. u1 runs over the geometric
/// intervals [1 - 2^-k, 1 - 2^-(k+1)] (k < kDfgU1Levels, the last one up to 1), each with an
/// 8-point Gauss-Legendre rule (they resolve the GGX tail, which lives at 1 - u1 ~ alpha^2);
/// u2 by the midpoint rule with kDfgU2Samples points. Sums in double.
///
/// TABLE: size x size nodes, node (i, j) at n.v = max(x_i^3, kDfgMinNdotV) and alpha = x_j^3,
/// x_k = k / (size - 1): cubic spacing crowds the nodes where the table bends, at grazing view
/// and small alpha (a uniform 64 x 64 grid interpolates 50x worse there). alpha = 0 is the
/// mirror (scale = 1 - Fc(n.v), bias = Fc(n.v)), which the VNDF rule gives exactly.
/// dfg_lookup() clamps n.v and alpha to [0, 1] and interpolates bilinearly in (cbrt(n.v),
/// cbrt(alpha)), the table's own coordinates.
#include <cstddef>
#include <vector>

namespace envmap {

constexpr int kDfgTableSize = 64;      ///< the cached table's nodes per axis
constexpr int kDfgU1Levels = 12;       ///< geometric intervals of u1
constexpr int kDfgU2Samples = 32;      ///< midpoint samples of u2
constexpr double kDfgMinNdotV = 1e-6;  ///< n.v of the first node row (n.v = 0 is singular)

struct DfgValue {
  double scale = 0.0;
  double bias = 0.0;
};

/// (scale, bias) above at one (n_dot_v, alpha), n_dot_v in (0, 1], alpha in [0, 1].
DfgValue dfg_integral(double n_dot_v, double alpha);

/// A size x size table (size >= 2), row-major: entry [i * size + j] is node (n.v_i, alpha_j).
/// Computed in parallel on `threads` (0 = all); bit-identical for any thread count.
std::vector<DfgValue> build_dfg_table(int size, int threads = 0);

/// The table of kDfgTableSize, built at first use (thread-safe) and cached for the process.
const std::vector<DfgValue>& dfg_table();

/// The node coordinate (n.v or alpha) of index k in a table of `size`: (k / (size - 1))^3.
double dfg_node(int k, int size);

/// Bilinear lookup in the cached table.
DfgValue dfg_lookup(double n_dot_v, double alpha);

}  // namespace envmap
