// The Hertz-Mindlin law with Tsuji damping (contact_law_hertz.h): the force
// by hand, the contact equation against Hertz's closed-form collision time,
// and head-on collisions in the engine, whose restitution must be the same
// at impact speeds a factor 30 apart (the point of Tsuji's damping) and equal
// to the law's own e_n. (The golden hash of a bed under this law is in
// test_paper_scene.cpp, beside the linear law's.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/collision.h"
#include "dem/contact_laws.h"
#include "dem_test_util.h"

namespace granudrag::dem {
namespace {

ContactParams hertz(double eta_n) {
  ContactParams c;
  c.law = ContactLaw::HertzMindlinTsuji;
  c.eta_n = eta_n;
  return c;
}

TEST(HertzMindlin, ForceByHand) {
  const HertzMindlinTsuji law = HertzMindlinTsuji::from(hertz(1.0));
  // delta = 0.01 d, r_eff = 0.25 d: sqrt(r_eff delta) = 0.05, its root 0.2236.
  const double a = 0.05, q = std::sqrt(0.05);
  double xi = 0.0;
  const ContactForce f = law.evaluate({0.01, -0.1, 0.002, 0.001, 0.25}, xi);
  EXPECT_NEAR(f.fn, a * 0.01 + q * 0.1, 1e-16);  // k_n a delta - eta_n q v_n
  EXPECT_FALSE(f.sliding);
  EXPECT_DOUBLE_EQ(xi, 0.001);
  EXPECT_NEAR(f.ft, -a * 0.001 - q * 0.002, 1e-16);  // -k_t a xi - eta_t q v_t
  // Past the cap: F_t = -mu F_n and the spring is reset to match it.
  double xs = 0.0;
  const ContactForce s = law.evaluate({0.01, -0.1, 0.002, 0.5, 0.25}, xs);
  EXPECT_TRUE(s.sliding);
  EXPECT_NEAR(s.ft, -0.2 * s.fn, 1e-16);
  EXPECT_NEAR(-a * xs - q * 0.002, s.ft, 1e-16);
  // No stiffness at zero overlap: no force and no spring.
  double x0 = 0.3;
  const ContactForce z = law.evaluate({0.0, 0.0, 0.0, 0.0, 0.25}, x0);
  EXPECT_EQ(z.fn, 0.0);
  EXPECT_EQ(z.ft, 0.0);
}

// Undamped, x'' = -x^(3/2) from x' = 1 rebounds at speed 1 after
// 2 x_p Gamma(7/5) sqrt(pi) / Gamma(9/10), x_p = (5/4)^(2/5) its largest
// overlap (energy 1/2 v^2 + 2/5 x^(5/2) = 1/2): 3.218, Hertz's t_c.
TEST(HertzMindlin, ContactEquationGivesHertzCollisionTime) {
  const TsujiContact c = tsuji_contact(0.0);
  const double peak = std::pow(1.25, 0.4);
  const double duration = 2.0 * peak * std::tgamma(1.4) * std::sqrt(M_PI) / std::tgamma(0.9);
  std::printf("undamped: duration %.7f (closed form %.7f), peak %.7f (%.7f), e %.8f\n", c.duration,
              duration, c.peak, peak, c.restitution);
  EXPECT_NEAR(c.duration, duration, 1e-6);
  EXPECT_NEAR(c.peak, peak, 1e-7);
  EXPECT_NEAR(c.restitution, 1.0, 1e-7);
  // Damping lowers e monotonically.
  double last = 1.0;
  for (const double beta : {0.1, 0.3, 0.6, 1.0, 1.5}) {
    const double e = tsuji_contact(beta).restitution;
    EXPECT_LT(e, last) << "beta " << beta;
    EXPECT_GE(e, 0.0);
    last = e;
  }
  // The collision time falls as v^(-1/5).
  const HertzMindlinTsuji law = HertzMindlinTsuji::from(hertz(0.3));
  EXPECT_NEAR(law.collision_time(0.5, 0.25, 0.32) / law.collision_time(0.5, 0.25, 0.01),
              std::pow(32.0, -0.2), 1e-12);
}

struct Collision {
  double e_mean = 0, e_lo = 0, e_hi = 0, contact_time = 0;
};

// The small-small head-on collision at 8 onset phases (dem/collision.h).
Collision collide(const DynamicsParams& p, double v0) {
  const PhaseScanResult scan = small_small_restitution_scan(p, v0, 8);
  EXPECT_EQ(scan.ended, 8) << "v0 = " << v0;
  const CollisionSetup s = small_small_head_on(2.5 * v0 * p.dt, v0);
  const CollisionOutcome o = run_collision(s.scene, p, s.state, 0, 1);
  return {scan.mean, scan.lo, scan.hi, static_cast<double>(o.contact_steps) * p.dt};
}

TEST(HertzMindlin, RestitutionDoesNotDependOnTheImpactSpeed) {
  DynamicsParams p = test::frictionless_bottom(0.0);
  p.contact = hertz(0.3);
  const double m_eff = 0.5, r_eff = 0.25;
  const double exact = normal_restitution(p.contact, m_eff);
  p.dt = automatic_time_step(CollisionSetup{small_small_head_on(0.0, 0.1)}.scene, p);
  std::printf("beta = %.4f: e_n = %.5f, automatic dt = %.4f t0\n", 0.3 / std::sqrt(m_eff), exact,
              p.dt);
  EXPECT_GT(exact, 0.3);
  EXPECT_LT(exact, 0.9);
  for (const double v0 : {0.005, 0.03, 0.15}) {
    const Collision c = collide(p, v0);
    const double tc = collision_time(p.contact, m_eff, r_eff, v0);
    std::printf("v0 = %.3f: e_n %.5f [%.5f, %.5f] (law %.5f); contact %.3f t0 (law %.3f)\n", v0,
                c.e_mean, c.e_lo, c.e_hi, exact, c.contact_time, tc);
    EXPECT_NEAR(c.e_mean / exact, 1.0, 0.01) << "v0 = " << v0;
    EXPECT_NEAR(c.contact_time, tc, 1.5 * p.dt) << "v0 = " << v0;
  }
  // The linear law at the same e_n would not change with the speed either;
  // LAMMPS's hertz/history damping (sqrt(delta) scaling) would: Tsuji's does
  // not, which is what the loop above asserts to 1%.
}

}  // namespace
}  // namespace granudrag::dem
