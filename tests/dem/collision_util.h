// Head-on binary collisions for the DEM tests: a small disk against a small
// or large disk, a wall disk or an intruder, in the centre-of-mass frame, and
// the restitution and energy ratio a collision ends with.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem/collision.h"
#include "dem_test_util.h"

namespace granudrag::dem::test::collision {

enum class Partner { Small, Large, Wall, Intruder };

struct PairSetup {
  Scene scene;
  State state;
  std::size_t a = 0, b = 1;  // a is the small projectile, b the partner
  double m_eff = 0.5;
};

// Head-on collision along the line of centres at relative speed v0; the
// contact starts after a free flight of `gap` (d); gap < 0 starts in contact.
inline PairSetup head_on(Partner partner, double gap, double v0) {
  PairSetup s;
  const double rs = 0.5;
  switch (partner) {
    case Partner::Small:
    case Partner::Large: {
      const bool large = partner == Partner::Large;
      s.scene = test::open_scene(40.0, 40.0, large ? 1 : 2, large ? 1 : 0);
      const double rb = large ? 0.7 : 0.5;
      const double mb = large ? 1.96 : 1.0;
      const double d = rs + rb + gap;
      s.state = make_state(s.scene, {{-0.5 * d, 0.0, false}, {0.5 * d, 0.0, large}});
      // Centre-of-mass frame.
      s.state.vx[0] = v0 * mb / (1.0 + mb);
      s.state.vx[1] = -v0 * 1.0 / (1.0 + mb);
      s.m_eff = mb / (1.0 + mb);
      break;
    }
    case Partner::Wall: {
      s.scene = test::open_scene(10.0, 20.0, 1, 0);
      s.scene.walls = true;
      // Wall disk 4 of the bottom wall sits at x = -5 + 4.5 = -0.5.
      s.state = make_state(s.scene, {{-0.5, -10.0 + 1.0 + gap, false}});
      s.state.vy[0] = -v0;
      s.b = 1 + 4;
      s.m_eff = 1.0;
      break;
    }
    case Partner::Intruder: {
      s.scene = test::open_scene(40.0, 40.0, 1, 0);
      s.scene.n_intruders = 1;
      s.state = make_state(s.scene, {{-(5.0 + rs + gap), 0.0, false}});
      s.state.vx[0] = v0 * 100.0 / 101.0;
      s.state.vx[1] = -v0 * 1.0 / 101.0;
      s.b = 1;
      s.m_eff = 100.0 / 101.0;
      break;
    }
  }
  return s;
}

struct Outcome {
  double e_n;           // restitution from relative normal velocities
  double energy_ratio;  // kinetic energy after / before
};

inline Outcome collide(const PairSetup& s, const DynamicsParams& p) {
  const CollisionOutcome o = run_collision(s.scene, p, s.state, s.a, s.b);
  if (!o.ended) {
    ADD_FAILURE() << "collision did not end";
    return {0, 0};
  }
  return {o.e_n, o.energy_ratio};
}

inline DynamicsParams params_for(double dt) {
  DynamicsParams p = test::frictionless_bottom(dt);
  return p;
}

// The contact of a fixed-step scheme starts and ends at a random point
// inside a step; the dashpot force jumps there (from 0 to -eta v_n), which
// makes the error of a single collision first order in dt with a
// phase-dependent sign. We therefore scan the onset phase over one step and
// report the worst and the mean restitution.
struct PhaseScan {
  double worst = 0.0;         // max |e_n / e_exact - 1|
  double mean = 0.0;          // mean e_n / e_exact - 1
  double worst_energy = 0.0;  // max |KE_after / KE_before - 1|
  double mean_energy = 0.0;   // mean |KE_after / KE_before - 1|
};

inline PhaseScan phase_scan(Partner partner, double dt, const DynamicsParams& base,
                            int phases = 16) {
  const double v0 = 0.1;
  PhaseScan r;
  for (int k = 0; k < phases; ++k) {
    const double gap = (2.0 + (k + 0.5) / phases) * v0 * dt;
    PairSetup s = head_on(partner, gap, v0);
    DynamicsParams p = base;
    p.dt = dt;
    const double exact = normal_restitution(p.contact, s.m_eff);
    const Outcome o = collide(s, p);
    r.worst = std::max(r.worst, std::fabs(o.e_n / exact - 1.0));
    r.mean += (o.e_n / exact - 1.0) / phases;
    r.worst_energy = std::max(r.worst_energy, std::fabs(o.energy_ratio - 1.0));
    r.mean_energy += std::fabs(o.energy_ratio - 1.0) / phases;
  }
  return r;
}

}  // namespace granudrag::dem::test::collision
