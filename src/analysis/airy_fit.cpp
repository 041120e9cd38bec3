// The Airy fit (paper Sec. 3.2): full Fourier matrix from the exact stresses,
// selection of the paper's 35 x 35 C, the SVD solve, and the reconstruction
// on a grid. See airy_fit.h for the design.
#include "analysis/airy_fit.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace granudrag::analysis {

AiryFourierMatrix airy_fourier_matrix(double a, double rho, int n_nodes) {
  std::vector<double> t, w;
  gauss_legendre_pi(n_nodes, t, w);
  AiryFourierMatrix M = AiryFourierMatrix::Zero();
  ChiJ basis[kAiryUnknowns];
  for (int k = 0; k < n_nodes; ++k) {
    airy_basis_all(rho, t[k], basis);
    for (int i = 0; i < kAiryUnknowns; ++i) {
      const BipolarStress s = stress_from_chiJ(basis[i], a, rho, t[k]);
      const double comp[3] = {s.rr, s.rt, s.tt};
      for (int c = 0; c < 3; ++c) {
        const double v = comp[c] * w[k] / std::numbers::pi;
        for (int n = 0; n <= kAiryOrder; ++n) {
          M(airy_fourier_row(static_cast<AiryComponent>(c), true, n), i) += v * std::cos(n * t[k]);
          if (n > 0)
            M(airy_fourier_row(static_cast<AiryComponent>(c), false, n), i) +=
                v * std::sin(n * t[k]);
        }
      }
    }
  }
  return M;
}

AiryFitMatrix airy_fit_matrix(const AiryFourierMatrix& M) {
  using C = AiryComponent;
  AiryFitMatrix out;
  int r = 0;
  for (int n = 0; n <= kAiryOrder; ++n) out.row(r++) = M.row(airy_fourier_row(C::rr, true, n));
  for (int n = 1; n <= kAiryOrder; ++n) out.row(r++) = M.row(airy_fourier_row(C::rr, false, n));
  for (int n = 0; n <= kAiryOrder; ++n) out.row(r++) = M.row(airy_fourier_row(C::rt, true, n));
  for (int n = 1; n <= kAiryOrder; ++n) out.row(r++) = M.row(airy_fourier_row(C::rt, false, n));
  out.row(r++) = M.row(airy_fourier_row(C::rr, true, 0)) + M.row(airy_fourier_row(C::tt, true, 0));
  return out;
}

AiryFitMatrix airy_fit_matrix(const Bipolar& geo) {
  return airy_fit_matrix(airy_fourier_matrix(geo.a(), geo.rho0()));
}

AirySurfaceVector airy_surface_vector(const FourierSeries& rr, const FourierSeries& rt,
                                      const FourierSeries& tt) {
  if (rr.order() < kAiryOrder || rt.order() < kAiryOrder || tt.order() < kAiryOrder) {
    throw std::invalid_argument("airy_surface_vector: series of order >= 8 needed");
  }
  AirySurfaceVector v;
  int r = 0;
  for (int n = 0; n <= kAiryOrder; ++n) v[r++] = rr.c[n];
  for (int n = 1; n <= kAiryOrder; ++n) v[r++] = rr.s[n];
  for (int n = 0; n <= kAiryOrder; ++n) v[r++] = rt.c[n];
  for (int n = 1; n <= kAiryOrder; ++n) v[r++] = rt.s[n];
  v[r++] = rr.c[0] + tt.c[0];
  return v;
}

AiryFitResult airy_fit_solve(const AiryFitMatrix& C, const AirySurfaceVector& Sigma,
                             const AiryFitOptions& opt) {
  AiryFitResult res;
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(kAiryUnknowns);
  if (opt.column_scaling) {
    for (int j = 0; j < kAiryUnknowns; ++j) {
      const double m = C.col(j).cwiseAbs().maxCoeff();
      if (m > 0.0) scale[j] = 1.0 / m;
    }
  }
  const Eigen::MatrixXd Cs = C * scale.asDiagonal();
  const Eigen::MatrixXd Cd = C;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd0(Cd);  // singular values only
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Cs, Eigen::ComputeFullU | Eigen::ComputeFullV);
  res.singular_values = svd0.singularValues();
  res.singular_values_scaled = svd.singularValues();
  const auto cond_of = [](const Eigen::VectorXd& s) {
    const double smin = s[s.size() - 1];
    return smin > 0.0 ? s[0] / smin : std::numeric_limits<double>::infinity();
  };
  res.cond = cond_of(res.singular_values);
  res.cond_scaled = cond_of(res.singular_values_scaled);
  svd.setThreshold(opt.rank_tol);
  res.rank = static_cast<int>(svd.rank());
  const Eigen::VectorXd y = svd.solve(Eigen::VectorXd(Sigma));
  res.X = scale.asDiagonal() * y;
  const double nS = Sigma.norm();
  res.residual = nS > 0.0 ? (C * res.X - Sigma).norm() / nS : 0.0;
  return res;
}

AiryFitResult airy_fit(const Bipolar& geo, const FourierSeries& rr, const FourierSeries& rt,
                       const FourierSeries& tt, const AiryFitOptions& opt) {
  return airy_fit_solve(airy_fit_matrix(geo), airy_surface_vector(rr, rt, tt), opt);
}

AiryFitResult airy_fit_from_samples(const Bipolar& geo, const std::vector<double>& theta,
                                    const std::vector<BipolarStress>& samples,
                                    const AiryFitOptions& opt) {
  if (samples.size() != theta.size())
    throw std::invalid_argument("airy_fit_from_samples: size mismatch");
  std::vector<double> rr(theta.size()), rt(theta.size()), tt(theta.size());
  for (std::size_t k = 0; k < theta.size(); ++k) {
    rr[k] = samples[k].rr;
    rt[k] = samples[k].rt;
    tt[k] = samples[k].tt;
  }
  return airy_fit(geo, fourier_least_squares(theta, rr, kAiryOrder),
                  fourier_least_squares(theta, rt, kAiryOrder),
                  fourier_least_squares(theta, tt, kAiryOrder), opt);
}

CartesianStressField airy_reconstruct(const AiryCoefficients& X, const Bipolar& geo,
                                      const Grid2D& grid) {
  CartesianStressField f;
  f.grid = grid;
  f.xx.resize(grid.size());
  f.xy.resize(grid.size());
  f.yy.resize(grid.size());
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * grid.nx + i;
      const CartesianStress s = airy_stress_cartesian(X, geo, grid.x(i), grid.y(j));
      f.xx[k] = s.xx;
      f.xy[k] = s.xy;
      f.yy[k] = s.yy;
    }
  }
  return f;
}

std::vector<int> comparison_region(const Grid2D& grid, const Bipolar& geo, double half_size,
                                   double surface_band, RegionSide side) {
  std::vector<int> region(grid.size(), 0);
  const double Delta = geo.Delta(), R = 0.5 * geo.D();
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double x = grid.x(i), y = grid.y(j);
      const double r_up = std::hypot(x, y - 0.5 * Delta), r_lo = std::hypot(x, y + 0.5 * Delta);
      bool in = std::fabs(x) <= half_size && std::fabs(y) <= half_size &&
                r_up >= R + surface_band && r_lo >= R + surface_band;
      if (side == RegionSide::Front) in = in && x > 0.0;
      if (side == RegionSide::Rear) in = in && x < 0.0;
      region[static_cast<std::size_t>(j) * grid.nx + i] = in ? 1 : 0;
    }
  return region;
}

double relative_l2(const std::vector<const std::vector<double>*>& a,
                   const std::vector<const std::vector<double>*>& b,
                   const std::vector<int>& region) {
  double num = 0, den = 0;
  for (std::size_t c = 0; c < a.size(); ++c)
    for (std::size_t k = 0; k < region.size(); ++k)
      if (region[k]) {
        num += ((*a[c])[k] - (*b[c])[k]) * ((*a[c])[k] - (*b[c])[k]);
        den += (*b[c])[k] * (*b[c])[k];
      }
  return den > 0 ? std::sqrt(num / den) : std::nan("");
}

}  // namespace granudrag::analysis
