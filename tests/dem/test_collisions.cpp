// Binary collisions: normal restitution against the damped-oscillator value
// e_n = exp(-gamma t_c) for every pair type, its convergence in dt, energy
// conservation without damping, and the Coulomb bound on oblique impacts.
//
// Default dt = t_c/50 = pi/50 = 0.0628 t0 (small-small pair, paper
// parameters); the numbers asserted below are quoted in docs/performance.md
// and src/dem/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "collision_util.h"

namespace granudrag::dem {
namespace {

using test::pi;
using namespace test::collision;

TEST(Collision, DefaultTimeStepIsTcOver50) {
  const Scene scene = paper_scene();
  EXPECT_NEAR(shortest_collision_time(scene, DynamicsParams{}), pi(),
              1e-12);  // omega = 1 for m_eff = 1/2, eta = 1
  EXPECT_NEAR(default_time_step(scene, ContactParams{}), pi() / 50.0, 1e-15);
  EXPECT_NEAR(normal_restitution(ContactParams{}, 0.5), std::exp(-pi()), 1e-15);
  Simulation sim(test::open_scene(10, 10, 1, 0), DynamicsParams{},
                 make_state(test::open_scene(10, 10, 1, 0), {{0, 0, false}}));
  EXPECT_DOUBLE_EQ(sim.dt(), pi() / 50.0);
}

// e_n -> exp(-pi) as dt -> 0. The worst case over onset phases converges at
// first order (the dashpot jump at onset and separation); measured with
// dt = t_c/(K + 0.382) (incommensurate with t_c): 6.5% (K = 50), 3.6%, 1.9%,
// 0.95% (K = 400), observed orders 0.87, 0.93, 0.97.
TEST(Collision, SmallSmallRestitutionConvergesInDt) {
  std::vector<double> worst;
  for (const double steps : {50.0, 100.0, 200.0, 400.0}) {
    const PhaseScan r = phase_scan(Partner::Small, pi() / (steps + 0.382), params_for(0.0));
    worst.push_back(r.worst);
    std::printf("dt = t_c/%-4.0f worst |e_n/exp(-pi) - 1| = %.4f, mean e_n/exp(-pi) - 1 = %+.5f\n",
                steps, r.worst, r.mean);
  }
  for (std::size_t k = 1; k < worst.size(); ++k) {
    const double order = std::log2(worst[k - 1] / worst[k]);
    std::printf("observed order %.2f\n", order);
    EXPECT_GT(order, 0.8);
    EXPECT_LT(order, 1.3);
  }
  EXPECT_LT(worst.back(), 0.02);
}

// At the default dt = t_c/50 the restitution of a collision averaged over
// onset phases is within 5% of exp(-pi) (measured -1.0%); a single collision
// deviates by at most 11% (see docs/performance.md, "time step").
TEST(Collision, SmallSmallRestitutionAtDefaultDt) {
  const PhaseScan r = phase_scan(Partner::Small, pi() / 50.0, params_for(0.0), 40);
  std::printf("dt = t_c/50: mean e_n/exp(-pi) - 1 = %+.4f, worst %.4f\n", r.mean, r.worst);
  EXPECT_LT(std::fabs(r.mean), 0.05);
  EXPECT_LT(std::fabs(r.mean), 0.015);
  EXPECT_LT(r.worst, 0.12);
  // The usual single-collision check (contact from t = 0, no onset error).
  const Outcome o = collide(head_on(Partner::Small, -1e-12, 0.1), params_for(0.0));
  std::printf("contact from t = 0: e_n = %.5f (exp(-pi) = %.5f)\n", o.e_n, std::exp(-pi()));
  EXPECT_NEAR(o.e_n / std::exp(-pi()), 1.0, 0.05);
}

TEST(Collision, OtherPairsMatchTheDampedOscillator) {
  for (const Partner partner : {Partner::Large, Partner::Wall, Partner::Intruder}) {
    const double m_eff = head_on(partner, 0.0, 0.1).m_eff;
    const PhaseScan fine = phase_scan(partner, pi() / 400.0, params_for(0.0), 8);
    const PhaseScan coarse = phase_scan(partner, pi() / 50.0, params_for(0.0), 16);
    std::printf(
        "m_eff = %.4f (analytic e_n %.5f): t_c/400 worst %.4f; t_c/50 mean %+.4f worst %.4f\n",
        m_eff, normal_restitution(ContactParams{}, m_eff), fine.worst, coarse.mean, coarse.worst);
    EXPECT_LT(fine.worst, 0.02) << "m_eff = " << m_eff;
    EXPECT_LT(std::fabs(coarse.mean), 0.05) << "m_eff = " << m_eff;
  }
  // The analytic values themselves (small-large, small-wall).
  EXPECT_NEAR(normal_restitution(ContactParams{}, 1.96 / 2.96), 0.0866, 5e-4);
  EXPECT_NEAR(normal_restitution(ContactParams{}, 1.0), std::exp(-pi() / std::sqrt(3.0)), 1e-15);
}

// Without damping the energy error of one collision (worst over onset
// phases) falls as dt^2; at the default dt (pi/50) it is 9.0e-4 averaged over
// onset phases and 1.8e-3 in the worst phase.
TEST(Collision, UndampedEnergyErrorIsSecondOrder) {
  DynamicsParams p = params_for(0.0);
  p.contact.eta_n = 0.0;
  p.contact.eta_t = 0.0;
  std::vector<double> err;
  for (const double steps : {25.0, 50.0, 100.0}) {
    const PhaseScan r = phase_scan(Partner::Small, pi() / steps, p, 16);
    err.push_back(r.worst_energy);
    std::printf("dt = pi/%-4.0f worst relative energy error %.3e, mean %.3e\n", steps, err.back(),
                r.mean_energy);
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log2(err[k - 1] / err[k]);
    std::printf("observed order %.2f\n", order);
    EXPECT_NEAR(order, 2.0, 0.3);
  }
  EXPECT_LT(err[1], 2e-3);  // dt = pi/50, the default step, worst phase
  EXPECT_LT(phase_scan(Partner::Small, pi() / 50.0, p, 16).mean_energy, 1e-3);
}

// Oblique impacts: per step |F_t| <= mu max(F_n, 0), and the tangential
// impulse never exceeds mu times the (compressive) normal impulse. A shallow
// impact angle sticks, a grazing one slips.
struct ObliqueResult {
  int stick_steps = 0, slip_steps = 0;
  double jn = 0, jt = 0;
  double worst_ratio = 0;  // max |F_t| / (mu max(F_n, 0)) over steps with F_n > 0
};

ObliqueResult oblique(double impact_parameter) {
  const Scene scene = test::open_scene(40.0, 40.0, 2, 0);
  const double dt = pi() / 50.0, v0 = 0.1;
  State st = make_state(scene, {{-1.0, 0.0, false}, {1.0, impact_parameter, false}});
  st.vx[0] = 0.5 * v0;
  st.vx[1] = -0.5 * v0;
  DynamicsParams p = params_for(dt);
  Simulation sim(scene, p, st);
  ObliqueResult r;
  for (int k = 0; k < 3000; ++k) {
    sim.run(1);
    for (const ContactRecord& c : sim.contacts()) {
      r.jn += std::max(c.fn, 0.0) * dt;
      r.jt += c.ft * dt;
      if (c.fn > 0) r.worst_ratio = std::max(r.worst_ratio, std::fabs(c.ft) / (0.2 * c.fn));
      if (c.sliding)
        ++r.slip_steps;
      else
        ++r.stick_steps;
    }
  }
  return r;
}

TEST(Collision, ObliqueImpactObeysCoulomb) {
  const ObliqueResult stick = oblique(0.05);
  const ObliqueResult slip = oblique(0.8);
  std::printf("stick case: %d stick / %d slip steps, |J_t|/(mu J_n) = %.4f\n", stick.stick_steps,
              stick.slip_steps, std::fabs(stick.jt) / (0.2 * stick.jn));
  std::printf("slip case: %d stick / %d slip steps, |J_t|/(mu J_n) = %.4f\n", slip.stick_steps,
              slip.slip_steps, std::fabs(slip.jt) / (0.2 * slip.jn));
  for (const ObliqueResult* r : {&stick, &slip}) {
    EXPECT_GT(r->jn, 0.0);
    EXPECT_LE(std::fabs(r->jt), 0.2 * r->jn * (1.0 + 1e-12));
    EXPECT_LE(r->worst_ratio, 1.0 + 1e-9);
  }
  EXPECT_GT(stick.stick_steps, 0);
  EXPECT_LT(std::fabs(stick.jt), 0.2 * stick.jn * 0.9);  // clearly inside the cone
  EXPECT_GT(slip.slip_steps, 0);
  EXPECT_NEAR(std::fabs(slip.jt), 0.2 * slip.jn,
              0.2 * slip.jn * 0.05);  // on the cone while sliding
}

}  // namespace
}  // namespace granudrag::dem
