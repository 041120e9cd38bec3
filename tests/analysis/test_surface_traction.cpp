// Surface tractions from contact forces (analysis/surface_traction.h) and the
// force balances of the Airy fit, against numbers that come from outside the
// code under test: the sum of the applied forces, the elementary Airy
// function of a uniform pressure, the force carried by the multivalued part
// of chi (the jump of grad chi around the intruder), and an independent 2D
// quadrature of the coarse-graining kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"
#include "analysis/airy_stress.h"
#include "analysis/surface_traction.h"

using namespace granudrag::analysis;

namespace {

constexpr double kPi = std::numbers::pi;

// Random contact forces on the circle of radius R: points at random polar
// angles, a little inside the surface (the overlap), random forces.
std::vector<SurfaceContact> random_contacts(std::mt19937_64& rng, int n, double R) {
  std::uniform_real_distribution<double> angle(-kPi, kPi), force(-0.02, 0.02), sink(0.0, 0.01);
  std::vector<SurfaceContact> c;
  for (int i = 0; i < n; ++i) {
    const double p = angle(rng), r = R - sink(rng);
    c.push_back({r * std::cos(p), r * std::sin(p), force(rng), force(rng)});
  }
  return c;
}

// A load spread evenly over n contacts at uniform polar angles: traction
// t(phi) per unit length given as a function, force t ds at each point.
template <class T>
std::vector<SurfaceContact> spread_load(int n, double R, T traction) {
  std::vector<SurfaceContact> c;
  const double ds = 2.0 * kPi * R / n;
  for (int i = 0; i < n; ++i) {
    const double p = -kPi + (i + 0.5) * 2.0 * kPi / n;
    const auto t = traction(p);
    c.push_back({R * std::cos(p), R * std::sin(p), t[0] * ds, t[1] * ds});
  }
  return c;
}

SurfaceFitInput fit_input(const SurfaceNodes& nodes, const SurfaceTraction& t, double tt) {
  const SurfaceStress s = surface_stress(nodes, t);
  return {s.rr, s.rt, std::vector<double>(nodes.size(), tt)};
}

}  // namespace

TEST(SurfaceTraction, RandomContactSetsIntegrateToTheirForceSum) {
  std::mt19937_64 rng(7);
  for (double Delta : {12.0, 20.0, 30.0}) {
    const Bipolar geo(Delta, 10.0);
    for (int K : {17, 64, 256}) {
      const SurfaceNodes nodes = surface_nodes(geo, K);
      for (int trial = 0; trial < 5; ++trial) {
        const auto contacts = random_contacts(rng, 40, 5.0);
        double fx = 0, fy = 0, scale = 0;
        for (const auto& c : contacts) {
          fx += c.fx;
          fy += c.fy;
          scale += std::hypot(c.fx, c.fy);
        }
        for (double w : {0.5, 2.0}) {
          const PlaneForce F = traction_force(nodes, surface_traction(nodes, contacts, w));
          EXPECT_NEAR(F.x, fx, 1e-12 * scale) << "Delta " << Delta << " K " << K << " w " << w;
          EXPECT_NEAR(F.y, fy, 1e-12 * scale) << "Delta " << Delta << " K " << K << " w " << w;
        }
      }
    }
  }
}

// The arc elements J dvartheta and the node polar angles are right when the
// analytic kernel, not renormalised, already integrates to one: the
// trapezoidal rule in vartheta integrates a Gaussian of width w/J in
// vartheta to ~exp(-pi^2 (w/J)^2 / h^2), h = 2 pi/K, largest at the top
// (J = a/(cosh rho0 - 1)): exp(-15) at Delta = 12 d with K = 64, so K = 256
// here puts it far below 1e-10.
TEST(SurfaceTraction, TheArcElementsIntegrateTheAnalyticKernel) {
  std::mt19937_64 rng(11);
  for (double Delta : {12.0, 20.0}) {
    const Bipolar geo(Delta, 10.0);
    const SurfaceNodes nodes = surface_nodes(geo, 256);
    double total = 0.0;
    for (double ds : nodes.ds) total += ds;
    EXPECT_NEAR(total, kPi * 10.0, 1e-12 * kPi * 10.0);  // the circumference
    for (const auto& c : random_contacts(rng, 20, 5.0)) {
      const SurfaceContact unit{c.x, c.y, 1.0, 0.0};
      const PlaneForce F = traction_force(nodes, surface_traction_unnormalised(nodes, {unit}, 2.0));
      EXPECT_NEAR(F.x, 1.0, 1e-10);
      EXPECT_NEAR(F.y, 0.0, 1e-14);
    }
  }
}

// A radial push at the top point gives sigma_rr > 0 (compression) there, no
// shear, and its series integrates back to the force.
TEST(SurfaceTraction, APushAtTheTopIsCompressiveAndItsSeriesCarriesTheForce) {
  const Bipolar geo(20.0, 10.0);
  const SurfaceNodes nodes = surface_nodes(geo, 64);
  const std::vector<SurfaceContact> push = {{0.0, 5.0, 0.0, -0.01}};  // disk on top pushes down
  const SurfaceStress s = surface_stress(nodes, surface_traction(nodes, push, 2.0));
  // vartheta = 0 is the top: the nodes next to it.
  EXPECT_GT(s.rr[31], 0.0);
  EXPECT_GT(s.rr[32], 0.0);
  EXPECT_NEAR(s.rr[31], s.rr[32], 1e-15);
  EXPECT_NEAR(s.rt[31], -s.rt[32], 1e-15);
  const FourierSeries rr = fourier_dft_uniform(s.rr, 8, nodes.theta0());
  const FourierSeries rt = fourier_dft_uniform(s.rt, 8, nodes.theta0());
  const PlaneForce F = fourier_surface_force(nodes, rr, rt);
  EXPECT_NEAR(F.y, -0.01, 1e-3 * 0.01);
  EXPECT_NEAR(F.x, 0.0, 1e-12);
}

// Random contact sets: the order-8 series of the tractions still carry the
// contact force, to well within the 1% the fit stage asserts (the modes
// above 8 meet a weight that falls like e^(-n rho0)).
TEST(SurfaceTraction, TheOrderEightSeriesCarryTheContactForce) {
  std::mt19937_64 rng(3);
  for (double Delta : {15.0, 20.0, 30.0}) {
    const Bipolar geo(Delta, 10.0);
    const SurfaceNodes nodes = surface_nodes(geo, 64);
    for (int trial = 0; trial < 10; ++trial) {
      // Disks pushing on the surface (normal force up to 0.01, friction up
      // to 0.2 of it), more of them and harder in front (x > 0), as when
      // the bed resists a pull along +x.
      std::uniform_real_distribution<double> angle(-kPi, kPi), u(0.0, 1.0), v(-1.0, 1.0);
      std::vector<SurfaceContact> contacts;
      double total = 0.0;
      for (int i = 0; i < 60; ++i) {
        const double p = angle(rng), nx = std::cos(p), ny = std::sin(p);
        const double fn = 0.01 * u(rng) * (1.0 + 2.0 * std::max(0.0, nx)), ft = 0.2 * fn * v(rng);
        contacts.push_back({5.0 * nx, 5.0 * ny, -fn * nx - ft * ny, -fn * ny + ft * nx});
        total += std::hypot(fn, ft);
      }
      const PlaneForce direct = contact_force_sum(contacts);
      const SurfaceStress s = surface_stress(nodes, surface_traction(nodes, contacts, 2.0));
      const PlaneForce F =
          fourier_surface_force(nodes, fourier_dft_uniform(s.rr, 8, nodes.theta0()),
                                fourier_dft_uniform(s.rt, 8, nodes.theta0()));
      const double err = std::hypot(F.x - direct.x, F.y - direct.y);
      EXPECT_LT(err, 0.01 * std::hypot(direct.x, direct.y)) << "Delta " << Delta;
      EXPECT_LT(err, 5e-4 * total) << "Delta " << Delta;
    }
  }
}

// Mirror: contacts on the lower intruder that are the mirror images of the
// upper one's give, once mirrored, the upper one's tractions.
TEST(SurfaceTraction, TheMirroredLowerIntruderMatchesItsMirrorImage) {
  std::mt19937_64 rng(5);
  const Bipolar geo(20.0, 10.0);
  const SurfaceNodes nodes = surface_nodes(geo, 64);
  const auto upper = random_contacts(rng, 30, 5.0);
  std::vector<SurfaceContact> lower;
  for (const auto& c : upper) lower.push_back({c.x, -c.y, c.fx, -c.fy});
  const SurfaceTraction a = surface_traction(nodes, upper, 2.0);
  const SurfaceTraction b = surface_traction(nodes, mirror_to_upper(lower), 2.0);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    EXPECT_NEAR(a.tx[k], b.tx[k], 1e-16);
    EXPECT_NEAR(a.ty[k], b.ty[k], 1e-16);
  }
  const PlaneForce f = contact_force_sum(lower);
  const PlaneForce g = contact_force_sum(upper);
  EXPECT_DOUBLE_EQ(f.x, g.x);
  EXPECT_DOUBLE_EQ(f.y, -g.y);
}

// The net force of the Airy field of paper Eq. (chi) on the upper surface,
// oint sigma . e_rho ds of its exact surface stresses, is the jump of grad
// chi around the intruder: 2 pi tanh(rho0/2) (E + G) along x, -2 pi F along
// y (F = x2, the coefficient of vartheta sin(vartheta)).
TEST(SurfaceTraction, TheAiryFieldCarriesItsMultivaluedTermsForce) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double Delta : {15.0, 20.0, 30.0}) {
    const Bipolar geo(Delta, 10.0);
    const SurfaceNodes nodes = surface_nodes(geo, 4096);
    for (int trial = 0; trial < 3; ++trial) {
      AiryCoefficients X = AiryCoefficients::Zero();
      for (int i = 0; i < kAiryUnknowns; ++i) X[i] = 1e-3 * u(rng) * std::pow(0.3, i % 8);
      SurfaceTraction t;
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const BipolarStress s = airy_stress_bipolar(X, geo.a(), geo.rho0(), nodes.theta[k]);
        t.tx.push_back(s.rr * nodes.erx[k] + s.rt * nodes.etx[k]);
        t.ty.push_back(s.rr * nodes.ery[k] + s.rt * nodes.ety[k]);
      }
      const PlaneForce F = traction_force(nodes, t);
      const double expect = 2.0 * kPi * std::sqrt((Delta - 10.0) / (Delta + 10.0)) *
                            (X[airy_index::E] + X[airy_index::G]);
      EXPECT_NEAR(F.x, expect, 1e-4 * std::fabs(expect) + 1e-12) << "Delta " << Delta;
      const double expect_y = -2.0 * kPi * X[airy_index::F];
      EXPECT_NEAR(F.y, expect_y, 1e-4 * std::fabs(expect_y) + 1e-12) << "Delta " << Delta;
      const PlaneForce A = airy_net_force(geo, X);
      EXPECT_NEAR(A.x, expect, 1e-15);
      EXPECT_NEAR(A.y, expect_y, 1e-15);
    }
  }
}

// Uniform pressure p on both intruders, sigma = p 1 everywhere, is an exact
// elastic solution with the elementary Airy function chi = p (x^2 + y^2)/2,
// i.e. B1 = p a and every other coefficient zero (docs/airy-fit.md: B1
// cos(vartheta) is a uniform pressure B1/a). Spreading the Cartesian force
// components along the arc keeps the net force exactly but shortens a
// traction that turns with the normal: the angular mode m of the components
// is multiplied by the kernel's transform exp(-m^2 w^2 / (4 R^2)), so a
// pressure comes out as p exp(-w^2/(4 R^2)) (0.990 for w = 1 d, R = 5 d).
// A load that also carries a net force F_x fixes E + G = F_x/(2 pi
// tanh(rho0/2)), whatever its distribution. Both go through contacts ->
// tractions -> series -> fit.
TEST(SurfaceTraction, KnownLoadsGiveBackTheirAiryCoefficients) {
  for (double Delta : {15.0, 20.0}) {
    const Bipolar geo(Delta, 10.0);
    const AiryFitMatrix C = airy_fit_matrix(geo);
    const double p = 3e-3, R = 5.0;
    // Pressure: the material pushes inward, t = -p n_out.
    const auto pressure = spread_load(720, R, [&](double phi) {
      return std::array<double, 2>{-p * std::cos(phi), -p * std::sin(phi)};
    });
    for (double w : {0.5, 1.0, 2.0}) {
      const SurfaceNodes fine = surface_nodes(geo, 64 * traction_refinement(geo, 64, w));
      const SurfaceFitInput in = fit_input(fine, surface_traction(fine, pressure, w), p);
      const double shortened = p * std::exp(-w * w / (4.0 * R * R));
      for (std::size_t k = 0; k < fine.size(); ++k) {
        EXPECT_NEAR(in.rr[k], shortened, 1e-9 * p) << "w " << w;
        EXPECT_NEAR(in.rt[k], 0.0, 1e-9 * p) << "w " << w;
      }
    }
    const SurfaceNodes fine = surface_nodes(geo, 64 * traction_refinement(geo, 64, 0.5));
    SurfaceFitInput in = fit_input(fine, surface_traction(fine, pressure, 0.5), p);
    const AiryFitResult f = airy_fit_surface(C, fine, in).fit;
    EXPECT_NEAR(f.X[airy_index::B(1)], p * geo.a(), 3e-3 * p * geo.a()) << "Delta " << Delta;
    for (int i = 0; i < kAiryUnknowns; ++i)
      if (i != airy_index::B(1)) {
        EXPECT_NEAR(f.X[i], 0.0, 3e-3 * p * geo.a()) << airy_index::name(i);
      }

    // Pressure plus a resistance concentrated in front (x > 0): net force
    // Fx = -p_f int_{-pi/2}^{pi/2} cos^2 phi R dphi = -p_f pi R / 2.
    const double pf = 1e-3;
    const auto front = spread_load(720, R, [&](double phi) {
      const double c = std::max(0.0, std::cos(phi));
      return std::array<double, 2>{-p * std::cos(phi) - pf * c * c, -p * std::sin(phi)};
    });
    const double Fx = -pf * kPi * R / 2.0;
    EXPECT_NEAR(contact_force_sum(front).x, Fx, 1e-12);
    in = fit_input(fine, surface_traction(fine, front, 0.5), p);
    const AiryFitResult g = airy_fit_surface(C, fine, in).fit;
    const double EG = g.X[airy_index::E] + g.X[airy_index::G];
    EXPECT_NEAR(EG, Fx / (2.0 * kPi * std::sqrt((Delta - 10.0) / (Delta + 10.0))),
                0.01 * std::fabs(Fx))
        << "Delta " << Delta;
  }
}

// The share of the kernel exp(-r^2/w^2)/(pi w^2) centred on the surface
// that lies inside a ring of radius R + offset, against a direct 2D
// midpoint quadrature of the kernel.
TEST(SurfaceTraction, KernelMassInsideACircleMatchesA2DQuadrature) {
  const double w = 2.0, R = 5.0;
  for (double s : {0.0, 5.0, 5.5}) {
    for (double radius : {5.25, 5.5, 7.0, 10.0}) {
      const int n = 1200;
      const double h = 2.0 * radius / n;
      double m = 0.0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double x = -radius + (i + 0.5) * h, y = -radius + (j + 0.5) * h;
          if (x * x + y * y > radius * radius) continue;
          const double dx = x - s, dy = y;
          m += std::exp(-(dx * dx + dy * dy) / (w * w)) / (kPi * w * w) * h * h;
        }
      EXPECT_NEAR(kernel_mass_inside_circle(s, radius, w), m, 2e-3)
          << "s " << s << " radius " << radius;
    }
  }
  EXPECT_GT(material_fraction(R + 0.5, R, w), 0.5);
  EXPECT_LT(material_fraction(R + 0.5, R, w), 0.8);
}

// The refinement resolves the kernel at the top, where the arc elements are
// largest, and keeps the K nodes among the fine ones.
TEST(SurfaceTraction, RefinedNodesResolveTheKernelAndContainTheCoarseOnes) {
  for (double Delta : {12.0, 20.0}) {
    const Bipolar geo(Delta, 10.0);
    for (double w : {0.5, 1.0, 2.0}) {
      const int M = traction_refinement(geo, 64, w);
      EXPECT_EQ(M % 2, 1);
      const SurfaceNodes fine = surface_nodes(geo, 64 * M), coarse = surface_nodes(geo, 64);
      double ds_max = 0.0;
      for (double ds : fine.ds) ds_max = std::max(ds_max, ds);
      EXPECT_LE(ds_max, w / 3.0 * (1.0 + 1e-12));
      if (M > 1) {
        const SurfaceNodes rougher = surface_nodes(geo, 64 * (M - 2));
        double rough = 0.0;
        for (double ds : rougher.ds) rough = std::max(rough, ds);
        EXPECT_GT(rough, w / 3.0);  // the smallest such M
      }
      const std::vector<double> th = coarse_samples(fine.theta, M);
      ASSERT_EQ(th.size(), 64u);
      for (std::size_t k = 0; k < 64; ++k) EXPECT_NEAR(th[k], coarse.theta[k], 1e-13);
    }
  }
}

TEST(SurfaceTraction, ModelAmplitudeIsTheLeastSquaresScale) {
  const std::vector<double> model = {1.0, 2.0, -1.0, 4.0}, sim = {0.5, 1.0, -0.5, 100.0};
  EXPECT_DOUBLE_EQ(model_amplitude(model, sim, {1, 1, 1, 0}), 0.5);
  EXPECT_DOUBLE_EQ(model_amplitude(model, sim, {1, 0, 0, 0}), 0.5);
  EXPECT_TRUE(std::isnan(model_amplitude({0.0, 0.0}, {1.0, 1.0}, {1, 1})));
  EXPECT_THROW(model_amplitude({1.0}, {1.0, 2.0}, {1, 1}), std::invalid_argument);
}
