// Numerical stability on stiff and extreme cases (docs/stability.md), at the
// engine level: every case ends in a correct result or a clear error, and
// no state ever holds a NaN.
//   - stiff contacts, k_n x100 and x1e4, with the automatic time step: the
//     step follows t_c, and e_n matches the damped oscillator (written out
//     in this file, not taken from the engine);
//   - a step beyond a stability bound is refused, naming the bound;
//   - damping from e_n -> 1 (eta = 0: energy kept) to e_n -> 0 (critical and
//     over-damped: the automatic step stays inside the dashpot limit, which
//     t_c/50 alone does not);
//   - a long run (10^6 steps) of an intruder dragged many times across the
//     periodic boundary: wall disks never move, tangential springs stay within
//     the Coulomb bound, the unwrapped intruder coordinate agrees with the
//     wrapped one to rounding, no NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "collision_util.h"
#include "dem/pack.h"

namespace granudrag::dem {
namespace {

using namespace test::collision;

bool all_finite(const State& s) {
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy})
    for (double a : *v)
      if (!std::isfinite(a)) return false;
  return true;
}

// The damped linear oscillator of one small-small contact, written out here
// rather than taken from the engine: m_eff = m/2 = 0.5, gamma = eta/(2 m_eff),
// omega = sqrt(k/m_eff - gamma^2); the contact lasts t_c = pi/omega and the
// rebound speed is exp(-gamma t_c) of the approach speed. Over-damped
// (omega^2 <= 0): the pair never rebounds, e = 0.
struct Oscillator {
  double t_c, e;
};
Oscillator small_small_oscillator(double k, double eta) {
  const double m_eff = 0.5;
  const double gamma = eta / (2.0 * m_eff);
  const double w2 = k / m_eff - gamma * gamma;
  if (w2 <= 0.0) return {std::numeric_limits<double>::infinity(), 0.0};
  const double w = std::sqrt(w2);
  return {M_PI / w, std::exp(-gamma * M_PI / w)};
}

// Phase-averaged small-small restitution against the damped oscillator.
struct Restitution {
  double mean_rel_error;
  double exact;
  double dt;
};
Restitution small_small_restitution(const ContactParams& c) {
  DynamicsParams p = test::frictionless_bottom(0.0);
  p.contact = c;
  const Scene scene = head_on(Partner::Small, 0.0, 0.1).scene;
  const double dt = automatic_time_step(scene, p);
  const PhaseScan r = phase_scan(Partner::Small, dt, p, 8);
  return {r.mean, small_small_oscillator(c.kn, c.eta_n).e, dt};
}

TEST(Stability, StiffContactsTakeTheirOwnStepAndKeepRestitution) {
  for (double k : {100.0, 1.0e4}) {
    ContactParams c;
    c.kn = k;
    c.kt = k;
    const Restitution r = small_small_restitution(c);
    // The step follows t_c of the stiff pair, t_c/50 (the caps do not bind):
    // t_c = pi / sqrt(2k - 1), 0.2227 and 0.02221 t0.
    const Oscillator o = small_small_oscillator(k, 1.0);
    EXPECT_NEAR(r.dt, o.t_c / 50.0, 1e-12 * r.dt) << "k_n = " << k;
    // eta = 1 is lighter damping on a stiffer spring: e_n = 0.8004 and 0.9780,
    // measured to 5e-4 and 5e-5 (relative); 1% fails any factor on gamma.
    EXPECT_NEAR(r.exact, k == 100.0 ? 0.8004 : 0.9780, 1e-4) << "k_n = " << k;
    EXPECT_LT(std::fabs(r.mean_rel_error), 2e-3) << "k_n = " << k << ", exact " << r.exact;
    std::printf("k_n = %g: dt = %.4g, e_n exact %.4f, phase-mean error %+.2e\n", k, r.dt, r.exact,
                r.mean_rel_error);
  }
}

TEST(Stability, StiffContactsRefuseTheSoftStep) {
  const Scene scene = test::open_scene(20.0, 20.0, 1, 0);
  DynamicsParams p;
  p.contact.kn = p.contact.kt = 1.0e4;
  p.dt = 3.14159265358979 / 50.0;  // the paper's step for k_n = 1
  try {
    Simulation sim(scene, p, make_state(scene, {{0.0, 0.0, false}}));
    FAIL() << "a step beyond the spring bound was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("normal spring"), std::string::npos) << m;
    EXPECT_NE(m.find("automatic step"), std::string::npos) << m;
  }
}

TEST(Stability, UndampedContactsKeepTheEnergy) {
  ContactParams c;
  c.eta_n = c.eta_t = 0.0;
  DynamicsParams p = test::frictionless_bottom(0.0);
  p.contact = c;
  const Scene scene = head_on(Partner::Small, 0.0, 0.1).scene;
  const PhaseScan r = phase_scan(Partner::Small, automatic_time_step(scene, p), p, 8);
  EXPECT_LT(r.worst_energy, 2e-3);  // e_n = 1: second-order energy error only
  EXPECT_LT(r.worst, 2e-3);
}

TEST(Stability, StrongDampingStaysInsideTheDashpotLimit) {
  // eta_n = 2 sqrt(k m_eff) = sqrt(2) is critical for the small-small pair
  // (t_c diverges); 10 and 100 are over-damped (no rebound, e_n = 0).
  for (double eta : {1.3, std::sqrt(2.0), 10.0, 100.0}) {
    ContactParams c;
    c.eta_n = c.eta_t = eta;
    DynamicsParams p = test::frictionless_bottom(0.0);
    p.contact = c;
    const Scene scene = head_on(Partner::Small, 0.0, 0.1).scene;
    const double dt = automatic_time_step(scene, p);
    ASSERT_TRUE(std::isfinite(dt) && dt > 0.0) << "eta = " << eta;
    EXPECT_LE(eta * dt / 0.5, 0.5 + 1e-12) << "eta dt / m_eff beyond a quarter of the limit 2";
    EXPECT_NO_THROW(check_time_step(dt, scene, p)) << "eta = " << eta;
    // A head-on collision: the pair ends at rest relative to each other
    // (over-damped) or rebounds weakly, and nothing is NaN.
    PairSetup s = head_on(Partner::Small, 2.5 * 0.1 * dt, 0.1);
    Simulation sim(s.scene, p, s.state);
    sim.run(20000);
    const State now = sim.state();
    ASSERT_TRUE(all_finite(now)) << "eta = " << eta;
    const double v_rel = now.vx[0] - now.vx[1];
    const double e_exact = small_small_oscillator(1.0, eta).e;
    const double e_measured = -v_rel / 0.1;  // separating over approach speed
    std::printf("eta = %.4g: dt = %.4g, e_n exact %.4e, measured %.4e\n", eta, dt, e_exact,
                e_measured);
    if (e_exact > 0.0) {
      // Under-damped (eta = 1.3): e_n = 6.5e-4; measured 7.4e-4 (+13%: at
      // this step gamma dt = 0.12, the split-step dashpot's error). Within
      // 25%, so a factor 2 on the rebound, or a rebound the wrong way, fails.
      EXPECT_NEAR(e_exact, 6.5e-4, 0.1e-4);
      EXPECT_NEAR(e_measured, e_exact, 0.25 * e_exact) << "eta = " << eta;
    } else {
      // Critical and over-damped: no rebound at all; the pair may drift
      // apart only by the tail of the dashpot's push, far below the
      // under-damped case's 6.5e-4, and never toward each other.
      EXPECT_GE(e_measured, 0.0) << "eta = " << eta;
      EXPECT_LT(e_measured, 1e-4) << "eta = " << eta;
    }
  }
}

TEST(Stability, LongDragAcrossThePeriodicBoundary) {
  // A small bed: 60 + 60 disks (phi ~ 0.68), bumpy walls, one intruder of
  // D = 4 dragged through it with bottom friction and rotation, 10^6 steps
  // (~6.3e4 t0); the intruder crosses the periodic boundary many times.
  Scene scene = test::open_scene(16.0, 14.0, 60, 60);
  scene.walls = true;
  scene.n_intruders = 1;
  scene.intruder_diameter = 4.0;
  const State st = pack(scene, PackParams{}, 7).state;
  DynamicsParams p;
  p.rotation = true;
  p.drag_force = 3.0e-3;  // below the whole bed's bottom friction, 3.6e-3
  Simulation sim(scene, p, st);
  const State s0 = sim.state();
  const std::int64_t n_mobile = sim.n_mobile();
  const std::int64_t n_wall = wall_count(scene);
  // 10^6 steps inside `make test`; GRANUDRAG_LONG_RUN_STEPS=10000000 runs
  // the 10^7-step version (docs/stability.md).
  const char* env_steps = std::getenv("GRANUDRAG_LONG_RUN_STEPS");
  const std::int64_t steps = env_steps ? std::atoll(env_steps) : 1000000;
  ASSERT_GE(steps, 1000000) << "GRANUDRAG_LONG_RUN_STEPS below 10^6";
  double max_spring_excess = 0.0;
  sim.run_sampled(steps, 100000, [&](Simulation& s) {
    for (const ContactRecord& c : s.contacts())
      max_spring_excess =
          std::max(max_spring_excess, std::fabs(c.ft) - p.contact.mu * std::max(c.fn, 0.0));
  });
  const State s1 = sim.state();
  ASSERT_TRUE(all_finite(s1));
  // Wall disks are bit-identical to where they started.
  for (std::int64_t w = n_mobile; w < n_mobile + n_wall; ++w) {
    EXPECT_EQ(s1.x[w], s0.x[w]) << "wall disk " << w;
    EXPECT_EQ(s1.y[w], s0.y[w]) << "wall disk " << w;
  }
  // Tangential forces within the Coulomb bound (to rounding).
  EXPECT_LE(max_spring_excess, 1e-12);
  // The intruder travelled many box widths; its unwrapped coordinate wraps
  // to its stored one to rounding of the unwrapped value.
  const double travelled = sim.intruder_x(0) - s0.x[n_mobile + n_wall];
  EXPECT_GT(travelled, 20.0 * scene.lx * static_cast<double>(steps) / 1e6)
      << "the intruder did not cross the boundary often";
  const double xu = sim.intruder_x(0);
  double wrapped = xu - scene.lx * std::floor((xu + 0.5 * scene.lx) / scene.lx);
  double stored = s1.x[n_mobile + n_wall];
  double diff = std::fabs(wrapped - stored);
  diff = std::min(diff, std::fabs(diff - scene.lx));
  EXPECT_LT(diff, 1e-9) << "unwrapped " << xu << " wraps to " << wrapped << ", stored " << stored;
  std::printf("travelled %.1f d (%.0f box widths) in %lld steps, max |f_t| - mu f_n = %.2e\n",
              travelled, travelled / scene.lx, static_cast<long long>(steps), max_spring_excess);
}

}  // namespace
}  // namespace granudrag::dem
