// Head-on binary collisions with the engine itself: the restitution a
// contact law gives at a time step, as the engine integrates it (paper
// Sec. 2: e_n = exp(-pi) for k_n = eta_n = 1 and a small-small pair).
//
// One driver for the tests (tests/dem/collision_util.h builds the partner
// geometries on it), the report's e_n row and the time-step study of
// bench_accuracy. A fixed-step scheme starts and ends a contact anywhere
// inside a step, and the dashpot force jumps there, so a single collision's
// e_n carries a first-order, phase-dependent error: the phase scan runs the
// collision at `phases` evenly spaced onset phases over one step and reports
// their mean and range.
#pragma once

#include <cstddef>
#include <cstdint>

#include "dem/params.h"
#include "dem/state.h"

namespace granudrag::dem {

struct CollisionOutcome {
  bool ended = false;              // the bodies separated within max_steps
  double e_n = 0.0;                // -v_n(after) / v_n(before), along the initial line of centres
  double energy_ratio = 0.0;       // kinetic energy after / before
  std::int64_t steps = 0;          // steps taken until separation
  std::int64_t contact_steps = 0;  // of which the bodies touched at the end of the step
};

// Runs `state` (bodies a and b approaching or in contact) until a and b,
// having touched, separate again; the normal is the initial line of centres.
CollisionOutcome run_collision(const Scene& scene, const DynamicsParams& params, const State& state,
                               std::size_t a, std::size_t b, std::int64_t max_steps = 200000);

// Two small disks (d, m) head-on along x in their centre-of-mass frame at
// relative speed v0 (d/t0), touching after a free flight `gap` (d); in an
// open 40 d x 40 d box without walls.
struct CollisionSetup {
  Scene scene;
  State state;
};
CollisionSetup small_small_head_on(double gap, double v0);

struct PhaseScanResult {
  int ended = 0;                          // collisions that ended (of `phases`)
  double mean = 0.0, lo = 0.0, hi = 0.0;  // e_n over the onset phases
  std::int64_t steps = 0;                 // steps of all collisions
};
// The small-small collision at `phases` onset phases: the free flight is
// (2 + (k + 1/2)/phases) v0 dt for k = 0 .. phases-1.
PhaseScanResult small_small_restitution_scan(const DynamicsParams& params, double v0, int phases);

}  // namespace granudrag::dem
