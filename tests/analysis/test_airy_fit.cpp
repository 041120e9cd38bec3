// Tests of the surface Fourier analysis and of the Airy fit
// (src/analysis/airy_fourier.h, airy_fit.h): Fourier estimators, the paper's
// Table 1 against the exact projection entry by entry (with the documented
// misprint), conditioning of C, recovery of a known X from synthetic surface
// data, and the reconstruction on a grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"

namespace ga = granudrag::analysis;
using std::numbers::pi;

namespace {

ga::AiryCoefficients random_X(unsigned seed, double rho0, bool balanced) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ga::AiryCoefficients X;
  for (int i = 0; i < ga::kAiryUnknowns; ++i) X[i] = u(rng);
  if (balanced) {  // every term of comparable size on the surface
    for (int n = 1; n <= 8; ++n) {
      X[ga::airy_index::A(n)] /= std::cosh((n + 1) * rho0);
      X[ga::airy_index::Ap(n)] /= std::cosh((n + 1) * rho0);
      X[ga::airy_index::B(n)] /= std::cosh((n - 1) * rho0);
      if (n >= 2) X[ga::airy_index::Bp(n)] /= std::cosh((n - 1) * rho0);
    }
  }
  return X;
}

// The fit of X's own surface stress, projected exactly onto its Fourier modes.
ga::AiryFitResult fit_own_surface_stress(const ga::AiryCoefficients& X, const ga::Bipolar& g) {
  const auto comp = [&](int c) {
    return ga::fourier_project([&](double t) {
      const ga::BipolarStress s = ga::airy_stress_bipolar(X, g.a(), g.rho0(), t);
      return c == 0 ? s.rr : (c == 1 ? s.rt : s.tt);
    });
  };
  return ga::airy_fit(g, comp(0), comp(1), comp(2));
}

ga::FourierSeries random_series(unsigned seed, int order) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ga::FourierSeries f{Eigen::VectorXd(order + 1), Eigen::VectorXd(order + 1)};
  for (int n = 0; n <= order; ++n) {
    f.c[n] = u(rng);
    f.s[n] = n == 0 ? 0.0 : u(rng);
  }
  return f;
}

}  // namespace

TEST(AiryFourier, LeastSquaresOnNonUniformAnglesIsExactForATrigPolynomial) {
  const ga::FourierSeries f = random_series(1, 8);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-pi, pi);
  std::vector<double> th(60), v(60);
  for (int k = 0; k < 60; ++k) {
    th[k] = u(rng);
    v[k] = f(th[k]);
  }
  const ga::FourierSeries g = ga::fourier_least_squares(th, v, 8);
  EXPECT_LT((g.c - f.c).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.s - f.s).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(
      ga::fourier_least_squares(std::vector<double>(16, 0.0), std::vector<double>(16, 0.0), 8),
      std::invalid_argument);
}

TEST(AiryFourier, UniformDFTIsExactAndEqualsLeastSquares) {
  const ga::FourierSeries f = random_series(3, 8);
  const int N = 36;  // > 2 * 8
  const double t0 = -pi + pi / N;
  std::vector<double> th(N), v(N);
  for (int k = 0; k < N; ++k) {
    th[k] = t0 + 2 * pi * k / N;
    v[k] = f(th[k]);
  }
  const ga::FourierSeries d = ga::fourier_dft_uniform(v, 8, t0);
  const ga::FourierSeries l = ga::fourier_least_squares(th, v, 8);
  EXPECT_LT((d.c - f.c).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((d.s - f.s).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((d.c - l.c).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_THROW(ga::fourier_dft_uniform(std::vector<double>(16, 0.0), 8), std::invalid_argument);
}

TEST(AiryFourier, GaussLegendreProjectionOfTheSawtooth) {
  // vartheta = 2 sum (-1)^(n+1) sin(n vartheta)/n on (-pi, pi): the series
  // behind the (E + G) coefficients 2, -1, 2/3, -1/2, ... of Table 1.
  const ga::FourierSeries f = ga::fourier_project([](double t) { return t; }, 8, 160);
  for (int n = 1; n <= 8; ++n) {
    EXPECT_NEAR(f.s[n], 2.0 * ((n % 2) ? 1.0 : -1.0) / n, 1e-14) << n;
    EXPECT_NEAR(f.c[n], 0.0, 1e-14);
  }
  EXPECT_NEAR(f.c[0], 0.0, 1e-14);
  std::vector<double> x, w;
  ga::gauss_legendre_pi(7, x, w);
  double sw = 0.0, sx4 = 0.0;
  for (int i = 0; i < 7; ++i) {
    sw += w[i];
    sx4 += w[i] * std::pow(x[i], 12);  // degree 12 < 2*7: exact
  }
  EXPECT_NEAR(sw, 2 * pi, 1e-13);
  EXPECT_NEAR(sx4, 2 * std::pow(pi, 13) / 13, 1e-8);
}

// Table 1 vs the exact projection, for Delta = 15, 20, 30 d (D = 10 d). All
// 54 x 35 entries agree to 1e-12 of the column's largest entry, except the
// misprint in b_{vartheta vartheta}^{(2)}: the paper prints
// 3(A'2 - 2A'3) cosh(2 rho) where the exact coefficient is
// 3(A'2 - 2A'3) cosh(4 rho). Exactly those two entries (A'2, A'3) differ, and
// they agree once cosh(2 rho) -> cosh(4 rho).
TEST(AiryFit, Table1AgreesWithExactProjectionExceptTheDocumentedMisprint) {
  using C = ga::AiryComponent;
  namespace ix = ga::airy_index;
  for (double Delta : {15.0, 20.0, 30.0}) {
    const ga::Bipolar g(Delta, 10.0);
    const ga::AiryFourierMatrix M = ga::airy_fourier_matrix(g.a(), g.rho0());
    const ga::AiryFourierMatrix T = ga::airy_fourier_matrix_table1(g.a(), g.rho0());
    const int bad_row = ga::airy_fourier_row(C::tt, false, 2);
    int mismatches = 0, nonzero = 0;
    for (int r = 0; r < ga::kAiryFourierRows; ++r) {
      for (int i = 0; i < ga::kAiryUnknowns; ++i) {
        const double tol = 1e-12 * M.col(i).cwiseAbs().maxCoeff();
        if (std::abs(T(r, i)) > tol) ++nonzero;
        if (std::abs(M(r, i) - T(r, i)) > tol) {
          ++mismatches;
          EXPECT_EQ(r, bad_row) << "row " << r << " col " << ix::name(i);
          EXPECT_TRUE(i == ix::Ap(2) || i == ix::Ap(3)) << ix::name(i);
        }
      }
    }
    EXPECT_EQ(mismatches, 2) << "Delta = " << Delta;
    EXPECT_GT(nonzero, 280);  // the comparison is not vacuous
    const double dc = (std::cosh(4 * g.rho0()) - std::cosh(2 * g.rho0())) / g.a();
    const double tolc = 1e-12 * M.col(ix::Ap(3)).cwiseAbs().maxCoeff();
    EXPECT_NEAR(T(bad_row, ix::Ap(2)) + 3 * dc, M(bad_row, ix::Ap(2)), tolc);
    EXPECT_NEAR(T(bad_row, ix::Ap(3)) - 6 * dc, M(bad_row, ix::Ap(3)), tolc);
    // The misprint is in a sine coefficient of sigma_tt, which C never uses:
    // C from Table 1 equals C from the exact projection.
    const ga::AiryFitMatrix Ce = ga::airy_fit_matrix(M), Ct = ga::airy_fit_matrix(T);
    for (int i = 0; i < ga::kAiryUnknowns; ++i) {
      EXPECT_LT((Ce.col(i) - Ct.col(i)).cwiseAbs().maxCoeff(),
                1e-12 * Ce.col(i).cwiseAbs().maxCoeff());
    }
  }
}

// Independent check of the Gauss-Legendre projection: with E = G = 0 the
// surface stresses are trigonometric polynomials of degree <= 9, so a uniform
// 40-point DFT of point evaluations is exact and must equal M X.
TEST(AiryFit, FourierMatrixEqualsUniformDFTWhenStressIsPeriodic) {
  const ga::Bipolar g(20.0, 10.0);
  ga::AiryCoefficients X = random_X(21, g.rho0(), true);
  X[ga::airy_index::E] = 0.0;
  X[ga::airy_index::G] = 0.0;
  const ga::AiryFourierMatrix M = ga::airy_fourier_matrix(g.a(), g.rho0());
  const Eigen::VectorXd MX = M * X;
  const int N = 40;
  std::vector<double> rr(N), rt(N), tt(N);
  for (int k = 0; k < N; ++k) {
    const ga::BipolarStress s = ga::airy_stress_bipolar(X, g.a(), g.rho0(), 2 * pi * k / N);
    rr[k] = s.rr;
    rt[k] = s.rt;
    tt[k] = s.tt;
  }
  const ga::FourierSeries f[3] = {ga::fourier_dft_uniform(rr), ga::fourier_dft_uniform(rt),
                                  ga::fourier_dft_uniform(tt)};
  const double scale = MX.cwiseAbs().maxCoeff();
  for (int c = 0; c < 3; ++c) {
    for (int n = 0; n <= 8; ++n) {
      EXPECT_NEAR(f[c].c[n], MX[ga::airy_fourier_row(static_cast<ga::AiryComponent>(c), true, n)],
                  1e-13 * scale);
      EXPECT_NEAR(f[c].s[n], MX[ga::airy_fourier_row(static_cast<ga::AiryComponent>(c), false, n)],
                  1e-13 * scale);
    }
  }
}

// Conditioning of C for D = 10 d (numbers in docs/airy-fit.md): full rank,
// cond_2(C) ~ 9.3e5, 1.3e7, 4.9e8 for Delta = 15, 20, 30 d, and below 100
// after column equilibration.
TEST(AiryFit, ConditionNumbers) {
  const double expected[3][2] = {{15.0, 9.264e5}, {20.0, 1.260e7}, {30.0, 4.884e8}};
  for (const auto& e : expected) {
    const ga::Bipolar g(e[0], 10.0);
    const ga::AiryFitResult r =
        ga::airy_fit_solve(ga::airy_fit_matrix(g), ga::AirySurfaceVector::Ones());
    EXPECT_EQ(r.rank, 35);
    EXPECT_NEAR(r.cond / e[1], 1.0, 1e-3) << e[0];
    EXPECT_LT(r.cond_scaled, 100.0) << e[0];
    EXPECT_LT(r.residual, 1e-13);
  }
}

// Recovery of a known X from synthetic surface data made by the forward
// evaluation (stresses at Gauss-Legendre nodes, projected). Bounds:
//  * balanced X (every term O(1) on the surface; the physical case, where
//    |x_i| falls off with the order, Fig. 6 of the paper): relative error
//    < 1e-12 for Delta = 15, 20, 30 d;
//  * x_i ~ U(-1, 1) for all i: the A8-type terms then dominate Sigma by
//    ~cosh(10 rho0), and the low-order x_i are only determined to about
//    eps cond_2(C): relative error < 1e-9 (15 d), 1e-8 (20 d), 1e-7 (30 d).
TEST(AiryFit, RecoversKnownXFromSyntheticSurfaceData) {
  const double bound_unbalanced[3] = {1e-9, 1e-8, 1e-7};
  int k = 0;
  for (double Delta : {15.0, 20.0, 30.0}) {
    const ga::Bipolar g(Delta, 10.0);
    for (bool balanced : {true, false}) {
      const ga::AiryCoefficients X = random_X(100 + k, g.rho0(), balanced);
      const ga::AiryFitResult r = fit_own_surface_stress(X, g);
      const double err = (r.X - X).norm() / X.norm();
      EXPECT_LT(err, balanced ? 1e-12 : bound_unbalanced[k])
          << "Delta " << Delta << " balanced " << balanced;
      EXPECT_LT(r.residual, 1e-13);
    }
    ++k;
  }
}

// End to end with the uniform-sample estimator: DEM-like samples at 90
// uniform angles of a field with E = G = 0 (periodic stress) give X back.
// With E or G != 0 a sampled estimator sees the aliased sawtooth
// (error ~ (n/N)^2), so this route is exact only for E = G = 0.
TEST(AiryFit, RecoversXFromUniformSurfaceSamples) {
  const ga::Bipolar g(20.0, 10.0);
  ga::AiryCoefficients X = random_X(7, g.rho0(), true);
  X[ga::airy_index::E] = 0.0;
  X[ga::airy_index::G] = 0.0;
  const int N = 90;
  std::vector<double> rr(N), rt(N), tt(N);
  for (int k = 0; k < N; ++k) {
    const double t = -pi + 2 * pi * (k + 0.5) / N;
    const ga::BipolarStress s = ga::airy_stress_bipolar(X, g.a(), g.rho0(), t);
    rr[k] = s.rr;
    rt[k] = s.rt;
    tt[k] = s.tt;
  }
  const double t0 = -pi + pi / N;
  const ga::AiryFitResult r =
      ga::airy_fit(g, ga::fourier_dft_uniform(rr, 8, t0), ga::fourier_dft_uniform(rt, 8, t0),
                   ga::fourier_dft_uniform(tt, 8, t0));
  EXPECT_LT((r.X - X).norm() / X.norm(), 1e-11);
}

// Same from non-uniform samples through airy_fit_from_samples (least
// squares, 120 random angles). E = G = 0 (no sawtooth), and the n = 8 terms
// off: they put cos/sin(9 vartheta) into the surface stress, which an order-8
// least-squares fit of samples would alias, whereas the n <= 7 terms give
// trigonometric polynomials of degree <= 8, for which the fit is exact.
TEST(AiryFit, RecoversXFromNonUniformSurfaceSamples) {
  namespace ix = ga::airy_index;
  const ga::Bipolar g(15.0, 10.0);
  ga::AiryCoefficients X = random_X(31, g.rho0(), true);
  X[ix::E] = X[ix::G] = 0.0;
  X[ix::A(8)] = X[ix::Ap(8)] = X[ix::B(8)] = X[ix::Bp(8)] = 0.0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-pi, pi);
  std::vector<double> th(120);
  std::vector<ga::BipolarStress> s(120);
  for (int k = 0; k < 120; ++k) {
    th[k] = u(rng);
    s[k] = ga::airy_stress_bipolar(X, g.a(), g.rho0(), th[k]);
  }
  const ga::AiryFitResult r = ga::airy_fit_from_samples(g, th, s);
  EXPECT_LT((r.X - X).norm() / X.norm(), 1e-11);
}

TEST(AiryFit, SimpleChiIsRecoveredFromItsOwnSurfaceStress) {
  const ga::Bipolar g(20.0, 10.0);
  const ga::AiryCoefficients X = ga::simple_airy(1.6e-2);
  const Eigen::VectorXd S = ga::airy_fit_matrix(g) * X;
  const ga::AiryFitResult r = ga::airy_fit_solve(ga::airy_fit_matrix(g), S);
  EXPECT_LT((r.X - X).norm() / X.norm(), 1e-12);
}

TEST(AiryFit, ReconstructionOnAGrid) {
  const ga::Bipolar g(20.0, 10.0);
  const ga::AiryCoefficients X = ga::simple_airy(1.6e-2);
  ga::Grid2D grid;
  grid.x0 = -20.0;
  grid.y0 = -25.0;
  grid.hx = grid.hy = 1.0;
  grid.nx = 41;
  grid.ny = 51;
  const ga::CartesianStressField f = ga::airy_reconstruct(X, g, grid);
  ASSERT_EQ(f.xx.size(), grid.size());
  std::size_t nan = 0, inside = 0;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * grid.nx + i;
      inside += g.inside_intruder(grid.x(i), grid.y(j)) ? 1 : 0;
      nan += std::isnan(f.xx[k]) ? 1 : 0;
      if (!std::isnan(f.xx[k])) {
        const ga::CartesianStress s = ga::airy_stress_cartesian(X, g, grid.x(i), grid.y(j));
        EXPECT_EQ(s.xy, f.xy[k]);
      }
    }
  }
  EXPECT_EQ(nan, inside);
  EXPECT_EQ(inside, 2u * 69u);  // lattice points strictly inside a circle of radius 5: 69
}

// Extreme geometries (docs/stability.md): nearly touching intruders
// (Delta - D = 2, 1, 0.5 d) and far apart ones (Delta = 40, 60 d, where the
// A8-type columns grow like cosh(10 rho0)). Column equilibration keeps the
// scaled system well conditioned throughout, so a balanced X (every term
// O(1) on the surface) comes back to 1e-10; the raw condition number is
// reported (and the fit stage refuses cond_scaled above fit.max_cond).
TEST(AiryFit, ExtremeGapsStaySolvableAfterScaling) {
  for (double Delta : {10.5, 11.0, 12.0, 40.0, 60.0}) {
    const ga::Bipolar g(Delta, 10.0);
    const ga::AiryCoefficients X = random_X(300, g.rho0(), true);
    const ga::AiryFitResult r = fit_own_surface_stress(X, g);
    const double err = (r.X - X).norm() / X.norm();
    std::printf("Delta/D = %.2f (rho0 = %.3f): cond %.3g, scaled %.3g, rank %d, X error %.2e\n",
                Delta / 10.0, g.rho0(), r.cond, r.cond_scaled, r.rank, err);
    EXPECT_EQ(r.rank, 35) << Delta;
    EXPECT_LT(r.cond_scaled, 1e3) << Delta;
    EXPECT_LT(err, 1e-10) << Delta;
  }
}
