// The Airy fit of paper Sec. 3.2: from the Fourier coefficients of the
// surface stresses of the upper intruder to the 35 unknowns X of Eq. (chi),
// by solving C X = Sigma_surf; then the reconstructed Cartesian field.
//
// Design.
//  * The surface Fourier coefficients are linear in X. The "full Fourier
//    matrix" M (54 x 35) maps X to the cosine and sine coefficients, n = 0..8,
//    of all three components sigma_{rho rho}, sigma_{rho vartheta},
//    sigma_{vartheta vartheta} on rho = rho0. Column i of M is built by
//    evaluating the exact stress of basis term i (airy_stress.h) at
//    Gauss-Legendre nodes in vartheta in (-pi, pi) and projecting
//    (airy_fourier.h). This is the trustworthy route: it relies only on the
//    stress formulas, which the tests check against Cartesian elasticity.
//  * C (35 x 35) is the selection of M's rows the paper uses:
//    Sigma_surf = (rr C(0..8), rr S(1..8), rt C(0..8), rt S(1..8),
//                  rr C(0) + tt C(0)).
//  * Table 1 of the paper is transcribed independently (airy_table1.cpp) as
//    the same 54 x 35 matrix, with the common prefactor 1/a applied (the
//    table's a^(n), b^(n) are a times the Fourier coefficients; a^(n) cosine,
//    b^(n) sine). The tests compare the two entry by entry;
//    docs/airy-fit.md lists the disagreements.
//  * The solve equilibrates the columns (each column of C divided by its
//    largest entry: the A_n, B_n columns grow like cosh(10 rho0)), then uses
//    an SVD of the scaled matrix. It reports the 2-norm condition number of
//    C and of the scaled C, the numerical rank and the relative residual, and
//    solves in the least-squares / minimum-norm sense if the rank is short.
//
// Units: lengths in d, stresses in k_n (2D, d = 1), X in k_n d.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "analysis/airy_fourier.h"
#include "analysis/airy_stress.h"
#include "analysis/bipolar.h"
#include "analysis/coarse_grid.h"

namespace granudrag::analysis {

/// Number of rows of the full Fourier matrix: 3 components x (9 cos + 9 sin).
inline constexpr int kAiryFourierRows = 3 * 2 * (kAiryOrder + 1);

/// Stress component on the surface.
enum class AiryComponent { rr = 0, rt = 1, tt = 2 };

/// Row of the full Fourier matrix for component comp, cosine (cosine = true)
/// or sine coefficient of order n (0..8; the sine n = 0 rows are zero).
constexpr int airy_fourier_row(AiryComponent comp, bool cosine, int n) {
  return static_cast<int>(comp) * 2 * (kAiryOrder + 1) + (cosine ? 0 : kAiryOrder + 1) + n;
}

using AiryFourierMatrix = Eigen::Matrix<double, kAiryFourierRows, kAiryUnknowns>;
using AiryFitMatrix = Eigen::Matrix<double, kAiryUnknowns, kAiryUnknowns>;
using AirySurfaceVector = Eigen::Matrix<double, kAiryUnknowns, 1>;

/// Full Fourier matrix from the exact stresses: on rho = rho (normally
/// Bipolar::rho0()), with a = Bipolar::a(); n_nodes Gauss-Legendre nodes in
/// vartheta. Entries in units of 1 (stress per unit x_i is 1/length).
AiryFourierMatrix airy_fourier_matrix(double a, double rho, int n_nodes = 160);

/// The same matrix as printed in the paper's Table 1 (transcribed verbatim,
/// typos included), multiplied by 1/a.
AiryFourierMatrix airy_fourier_matrix_table1(double a, double rho);

/// The 35 x 35 matrix C of C X = Sigma_surf (paper Sec. 3.2), selected from
/// a full Fourier matrix.
AiryFitMatrix airy_fit_matrix(const AiryFourierMatrix& M);

/// Convenience: C from the exact stresses at the upper surface of geo.
AiryFitMatrix airy_fit_matrix(const Bipolar& geo);

/// Sigma_surf from Fourier series of the three surface stresses (order >= 8;
/// only n <= 8 are used).
AirySurfaceVector airy_surface_vector(const FourierSeries& rr, const FourierSeries& rt,
                                      const FourierSeries& tt);

/// Result of the fit.
struct AiryFitResult {
  AiryCoefficients X = AiryCoefficients::Zero();
  double cond = 0.0;                ///< 2-norm condition number of C (SVD)
  double cond_scaled = 0.0;         ///< 2-norm condition number of C after column equilibration
  int rank = 0;                     ///< numerical rank of the scaled C (threshold rank_tol * s_max)
  double residual = 0.0;            ///< |C X - Sigma| / |Sigma| (0 when Sigma = 0)
  Eigen::VectorXd singular_values;  ///< of C, descending
  Eigen::VectorXd singular_values_scaled;  ///< of the scaled C, descending
};

struct AiryFitOptions {
  bool column_scaling = true;  ///< divide each column by its largest |entry|
  double rank_tol = 1e-13;     ///< relative singular-value threshold for the rank
};

/// Solve C X = Sigma (paper: X = C^-1 Sigma_surf) via SVD of the
/// column-equilibrated C; minimum-norm least squares if rank deficient.
AiryFitResult airy_fit_solve(const AiryFitMatrix& C, const AirySurfaceVector& Sigma,
                             const AiryFitOptions& opt = {});

/// All in one: Fourier series of the surface stresses of the upper intruder
/// (functions of vartheta) -> X, using C built from the exact stresses.
AiryFitResult airy_fit(const Bipolar& geo, const FourierSeries& rr, const FourierSeries& rt,
                       const FourierSeries& tt, const AiryFitOptions& opt = {});

/// All in one from DEM-style samples: surface stresses of the upper intruder
/// (bipolar components, e.g. from surface_ring_stress in coarse_grain.h) at
/// bipolar angles theta (any spacing, at least 17 distinct angles); each
/// component is reduced to its order-8 series by fourier_least_squares, then
/// airy_fit. With E + G != 0 the true surface stress contains a sawtooth that
/// an order-8 least-squares fit of samples aliases slightly; see
/// docs/airy-fit.md.
AiryFitResult airy_fit_from_samples(const Bipolar& geo, const std::vector<double>& theta,
                                    const std::vector<BipolarStress>& samples,
                                    const AiryFitOptions& opt = {});

/// Cartesian stress field on a grid (compression positive; NaN inside an
/// intruder).
struct CartesianStressField {
  Grid2D grid;
  std::vector<double> xx, xy, yy;
};

/// Reconstructed field sigma_xx, sigma_xy, sigma_yy of X on grid
/// (airy_stress_cartesian at every node).
CartesianStressField airy_reconstruct(const AiryCoefficients& X, const Bipolar& geo,
                                      const Grid2D& grid);

/// Which side of the pair a comparison region covers.
enum class RegionSide { Both, Front, Rear };

/// Nodes of grid where a model field is compared with the simulation: the
/// square |x|, |y| <= half_size around the pair, without the band of width
/// surface_band around either intruder surface (distance from a centre
/// >= D/2 + surface_band); Front keeps x > 0 (ahead of the pair, the drag
/// pulls along +x), Rear x < 0. 1 at a node of the region, 0 elsewhere.
std::vector<int> comparison_region(const Grid2D& grid, const Bipolar& geo, double half_size,
                                   double surface_band, RegionSide side = RegionSide::Both);

/// Relative L2 difference of fields a against b over the nodes of `region`
/// (1 = in), summed over components: sqrt(sum_c sum_k (a - b)^2 / sum_c
/// sum_k b^2); NaN when b is zero there.
double relative_l2(const std::vector<const std::vector<double>*>& a,
                   const std::vector<const std::vector<double>*>& b,
                   const std::vector<int>& region);

}  // namespace granudrag::analysis
