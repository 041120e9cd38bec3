#include "dem/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/pack.h"
#include "dem/simulation.h"

namespace granudrag::dem {

namespace {

double pair_distance(const State& s, std::size_t a, std::size_t b) {
  double dx = s.x[a] - s.x[b];
  if (dx > 0.5 * s.lx) dx -= s.lx;
  if (dx < -0.5 * s.lx) dx += s.lx;
  return std::hypot(dx, s.y[a] - s.y[b]);
}

}  // namespace

CollisionOutcome run_collision(const Scene& scene, const DynamicsParams& params, const State& st,
                               std::size_t a, std::size_t b, std::int64_t max_steps) {
  const double nx0 = st.x[a] - st.x[b], ny0 = st.y[a] - st.y[b];
  const double r0 = std::hypot(nx0, ny0);
  const double nx = nx0 / r0, ny = ny0 / r0;
  const double v_before = (st.vx[a] - st.vx[b]) * nx + (st.vy[a] - st.vy[b]) * ny;
  Simulation sim(scene, params, st);
  const double ke0 = sim.kinetic_energy();
  const double rc = st.radius[a] + st.radius[b];
  bool touched = pair_distance(st, a, b) < rc;
  CollisionOutcome out;
  for (std::int64_t k = 1; k <= max_steps; ++k) {
    sim.run(1);
    const State now = sim.state();
    const double dist = pair_distance(now, a, b);
    if (dist < rc) {
      touched = true;
      ++out.contact_steps;
    }
    if (touched && dist > rc) {
      const double v_after = (now.vx[a] - now.vx[b]) * nx + (now.vy[a] - now.vy[b]) * ny;
      out.ended = true;
      out.e_n = -v_after / v_before;
      out.energy_ratio = sim.kinetic_energy() / ke0;
      out.steps = k;
      return out;
    }
  }
  out.steps = max_steps;
  return out;
}

CollisionSetup small_small_head_on(double gap, double v0) {
  CollisionSetup s;
  s.scene.lx = 40.0;
  s.scene.ly = 40.0;
  s.scene.n_small = 2;
  s.scene.n_large = 0;
  s.scene.walls = false;
  s.scene.n_intruders = 0;
  const double d = 1.0 + gap;  // centre distance: the two radii and the gap
  s.state = make_state(s.scene, {{-0.5 * d, 0.0, false}, {0.5 * d, 0.0, false}});
  s.state.vx[0] = 0.5 * v0;
  s.state.vx[1] = -0.5 * v0;
  return s;
}

PhaseScanResult small_small_restitution_scan(const DynamicsParams& params, double v0, int phases) {
  PhaseScanResult r;
  r.lo = std::numeric_limits<double>::infinity();
  r.hi = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (int k = 0; k < phases; ++k) {
    const double gap = (2.0 + (k + 0.5) / phases) * v0 * params.dt;
    const CollisionSetup s = small_small_head_on(gap, v0);
    const CollisionOutcome o = run_collision(s.scene, params, s.state, 0, 1);
    r.steps += o.steps;
    if (!o.ended) continue;
    ++r.ended;
    sum += o.e_n;
    r.lo = std::min(r.lo, o.e_n);
    r.hi = std::max(r.hi, o.e_n);
  }
  r.mean = sum / phases;
  return r;
}

}  // namespace granudrag::dem
