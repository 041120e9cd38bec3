// The DEM time integrator: disks, bumpy walls, intruders, bottom friction.
//
// Equations of motion (paper Eq. 1): mobile disks
//   m_i dv_i/dt = sum_j F_ij - mu_b m_i g v_i/|v_i|,
// intruders move in x only (y fixed, no bottom friction):
//   M dV/dt = sum_j F_ij . e_x + F_drag,
// by default as one rigid group (one x velocity, total mass, total force;
// the paper fixes the distance between the intruders), optionally each on
// its own. Contact forces F_ij come from contact_law.h (Eqs. 2-3).
//
// Integrator: synchronised velocity Verlet (see simulation.cpp for the
// derivation and why): per step
//   1. half kick  v* = v + dt/2 a(t), then implicit bottom friction over dt/2
//   2. drift      x(t+dt) = x + dt v(t+dt/2)
//   3. forces at x(t+dt) with a full-step velocity estimate
//      v~ = friction(v(t+dt/2) + dt/2 a(t)); the tangential spring advances by
//      the exact relative displacement dt v_t(t+dt/2)
//   4. half kick  v(t+dt) = friction(v(t+dt/2) + dt/2 a(t+dt)).
// The two friction halves together remove mu_b g dt per step, or stop the
// disk exactly when its trial speed is within that budget.
//
// Determinism: every pair force is computed once and gathered per particle in
// ascending partner id (neighbor.h), reductions are maxima or fixed-block
// sums, so the state is bit-identical for any `threads` and for any
// neighbour-list rebuild schedule; a State saved with state() and resumed
// with a new Simulation continues bit-identically.
//
// Watchdog: NaN, an overlap above max_overlap_fraction of the smaller
// diameter of a pair, or a mobile disk beyond a wall line throws
// InstabilityError naming the step, the particle and the cause.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/params.h"
#include "dem/state.h"

namespace granudrag::dem {

// Progress callback: (steps done, total steps) of the current call.
using Progress = std::function<void(std::int64_t done, std::int64_t total)>;

class InstabilityError : public std::runtime_error {
 public:
  InstabilityError(std::int64_t step, std::int64_t particle, const std::string& cause);
  std::int64_t step() const { return step_; }
  std::int64_t particle() const { return particle_; }
  const std::string& cause() const { return cause_; }

 private:
  std::int64_t step_;
  std::int64_t particle_;
  std::string cause_;
};

// One open contact, for stress analysis (sum of r_ij F_ij per particle).
struct ContactRecord {
  std::int64_t i = 0, j = 0;          // particle ids (i < j; an intruder is always i)
  double branch_x = 0, branch_y = 0;  // r_i - r_j, minimum image, d
  double fx = 0, fy = 0;              // force on i from j (on j: the negative), k_n d
  // Normal (along n = branch/|branch|) and tangential (along t = (-n_y, n_x)) parts, k_n d.
  double fn = 0, ft = 0;
  double overlap = 0;    // r_i + r_j - |branch|, d
  double xi = 0;         // tangential spring, d
  bool sliding = false;  // at the Coulomb cap
};

// Intruder observables at one sampling instant.
struct IntruderSample {
  double time = 0;             // t0
  std::vector<double> x;       // unwrapped centre x, d
  std::vector<double> vx;      // d/t0
  std::vector<double> fx, fy;  // contact force at this instant (x: resistance, y: lift), k_n d
  // Contact force averaged over the steps since the previous sample, k_n d.
  std::vector<double> fx_mean, fy_mean;
  std::int64_t steps_averaged = 0;
};

class Simulation {
 public:
  // The state must come from pack(), equilibrate() or state() (ids ordered
  // mobile, wall, intruders). Throws std::invalid_argument on an
  // inconsistent state or parameters (including a dt beyond stability).
  Simulation(const Scene& scene, const DynamicsParams& params, const State& state);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances `steps` steps; progress is called at most ~100 times.
  void run(std::int64_t steps, const Progress& progress = {});

  // Runs `steps` steps and calls on_sample after every `every` steps.
  void run_sampled(std::int64_t steps, std::int64_t every,
                   const std::function<void(Simulation&)>& on_sample,
                   const Progress& progress = {});

  void set_drag_force(double drag_force);  // F_drag per intruder, k_n d
  double drag_force() const;
  // Constant external force on one mobile disk (tests, body forces), k_n d.
  void set_external_force(std::int64_t id, double fx, double fy);
  // Sets every intruder velocity to zero (end of equilibration).
  void stop_intruders();

  double time() const;
  std::int64_t step_count() const;
  double dt() const;
  int n_intruders() const;
  std::int64_t n_mobile() const;
  double intruder_x(int k) const;   // unwrapped, d
  double intruder_vx(int k) const;  // d/t0
  double intruder_fx(int k) const;  // contact force along x at the current time, k_n d
  double intruder_fy(int k) const;  // contact force along y (lift), k_n d
  // Intruder observables now, with contact forces averaged since the
  // previous call (resets the average).
  IntruderSample sample_intruders();

  double kinetic_energy() const;  // translational + rotational, mobile disks and intruders, k_n d^2
  double max_overlap() const;     // largest overlap of any open contact now, d
  std::int64_t neighbor_rebuilds() const;
  std::int64_t neighbor_pairs() const;   // disk-disk pairs in the current contact list
  std::int64_t candidate_pairs() const;  // disk-disk pairs in the current candidate list
  std::int64_t contact_list_draws()
      const;                        // contact lists drawn (one at every rebuild, and between)
  std::int64_t near_pairs() const;  // contact-list pairs within touch_skin of touching at the draw
  // Pair-steps in which a pair of the far block (beyond touch_skin at its
  // draw) touched, since construction.
  std::int64_t far_pair_contacts() const;

  State state() const;                          // the complete state
  std::vector<ContactRecord> contacts() const;  // open contacts with forces now
  // Positions of every particle (id order), for snapshots.
  void positions(std::vector<double>& x, std::vector<double>& y) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granudrag::dem
