// DEM integrator (paper Eqs. 1-3) with bumpy walls, intruders and bottom
// friction.
//
// Integrator: "synchronised" velocity Verlet.
//   Plain velocity Verlet as in LAMMPS evaluates the velocity-dependent
//   forces (dashpots, tangential spring increment) with the half-step
//   velocity v(t+dt/2) while positions are at t+dt. For a dissipative force
//   that is a first-order error, and Vyas et al. (Comput. Phys. Commun. 310,
//   109524, 2025) show it becomes unphysical with static friction once the
//   size ratio exceeds ~3 (ours is D/d = 10): the light disk's half-step
//   velocity lags its full-step value by dt/2 a, and a is large for a small
//   disk pressed by a large body. Here every quantity entering the force at
//   t+dt is taken at t+dt:
//     * positions x(t+dt) (exact Verlet drift);
//     * velocities: the full-step estimate v~ = v(t+dt/2) + dt/2 a(t), with
//       the bottom friction applied to it as to the real half kick, so a
//       stuck disk presents exactly zero velocity to its dashpots. This is
//       the Groot-Warren predictor with lambda = 1; it is second order,
//       where lambda = 1/2 (LAMMPS) is first order for dashpots;
//     * the tangential spring advances by dt v_t(t+dt/2), the exact relative
//       tangential displacement of the two disks over the step, so xi always
//       measures the displacement the positions actually underwent.
//   The head-on and no-damping tests measure the resulting orders.
//
// Bottom friction (Eq. 1, second line): Coulomb friction is set-valued at
// v = 0, so it is integrated implicitly: each half kick forms the trial
// velocity v* from all other forces and then either stops the disk
// (|v*| <= mu_b g dt/2: v = 0 exactly) or removes mu_b g dt/2 along v*. A
// disk under a force below mu_b m g therefore never moves, and a sliding
// disk decelerates at exactly mu_b g. The explicit sign law is available
// (BottomFriction::NaiveSign) for comparison; it jitters around v = 0.
//
// Parallel structure: one OpenMP team per chunk of steps; each thread owns a
// contiguous share of rows and one of disks (compute_shares: each cut so
// that every thread takes the same time over it, from the threads'
// measured rates), which with the packer's spatial numbering are bands of
// the box; two barriers per step (dem/barrier.h) between the phases
//   A kick + drift of the disk share (+ displacement for the skin; after
//     the first step of a run only the drift: E did the kicks)   | barrier
//   B neighbour rebuild when a disk may have moved half the skin (all
//     threads; new shares)
//   C disk-disk pair forces of the row share (one per pair, into pair
//     arrays): the near list's over the flat pair loop, then the far
//     block's, tested for contact and evaluated only where they touch
//     (far_pair_forces)
//   D intruder contacts of the row share's disks                   | barrier
//   E per-disk gather in ascending partner id (over the near list, or
//     over fixed slots per disk in a large system: gather_padded; a disk
//     with a touching far pair again over all its pairs), then the
//     second half kick, of the disk share, and, but in a run's last step,
//     the next step's first half kick and prediction from the same forces
//     (one pass over the disks fewer per step); the last thread sums and
//     moves the intruders
// and none after E: the next A of a thread reads only the disks it kicked.
// A thread thus reads another's data only across its band's edges: on two
// cores a step's cost is set by how many cache lines cross between them.
// No floating-point sum depends on the thread count.
//
// Speed: the three per-step loops (kick + drift, pair forces, kick) are free
// functions over restrict-qualified arrays with no branch in their bodies:
// outcomes that vary from element to element (touching, sliding, stuck on
// the bottom, wrapped across the boundary) are mask selects (dem/select.h).
// The pair loop runs flat over the pairs of the half list. With
// GRANUDRAG_ARCH=x86-64-v3 the compiler vectorises the pair loop and the
// kick + drift, four elements per instruction, and the second kick runs on
// Lane4, written out so that a group of four disks that all stay stuck on
// the bottom can skip the friction's square root and division (one branch
// per group, bottom_friction_stick). The portable build (SSE2 only) runs
// all three on Lane2, two elements per instruction, written out since the
// compiler does not vectorise the pair loop's indexed loads there
// (dem/lanes.h). Each lane does the arithmetic of one element in the same
// order, so the bits are those of a one-element-at-a-time loop in every
// build.
#include "dem/simulation_impl.h"

namespace granudrag::dem {

InstabilityError::InstabilityError(std::int64_t step, std::int64_t particle,
                                   const std::string& cause)
    : std::runtime_error("dem: instability at step " + std::to_string(step) + ", particle " +
                         std::to_string(particle) + ": " + cause),
      step_(step),
      particle_(particle),
      cause_(cause) {}

Simulation::Impl::Impl(const Scene& s, const DynamicsParams& prm, const State& st)
    : scene(s), p(prm) {
  validate_scene(scene);
  dt = resolve_time_step(scene, p);
  hdt = 0.5 * dt;
  mu_g = p.mu_bottom * p.gravity;
  threads = std::max(1, p.threads);
  drag_force = p.drag_force;
  if (!(p.neighbor_skin > 0) || !(p.intruder_skin > 0))
    throw std::invalid_argument("dem: neighbor_skin and intruder_skin must be positive (d)");
  p.contact_skin = resolve_contact_skin(p);
  if (!(p.contact_skin > 0) || !(p.contact_skin <= p.neighbor_skin))
    throw std::invalid_argument("dem: contact_skin = " + num(p.contact_skin) +
                                " d must lie in (0, neighbor_skin = " + num(p.neighbor_skin) +
                                " d], or be 0 for neighbor_skin / 5");
  if (p.contact_draw_min_steps < 0)
    throw std::invalid_argument("dem: contact_draw_min_steps = " +
                                std::to_string(p.contact_draw_min_steps) + " must be >= 0");
  if (!(p.touch_skin >= 0) || !std::isfinite(p.touch_skin))
    throw std::invalid_argument("dem: touch_skin = " + num(p.touch_skin) +
                                " d must be finite and >= 0");
  if (p.padded_gather_min_disks < 0)
    throw std::invalid_argument("dem: padded_gather_min_disks = " +
                                std::to_string(p.padded_gather_min_disks) + " must be >= 0");
  contact_skin_now = p.contact_skin;
  if (!(p.max_overlap_fraction > 0))
    throw std::invalid_argument("dem: max_overlap_fraction must be positive");
  overlap_limit = 2.0 * p.max_overlap_fraction;

  const std::size_t total = st.size();
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("dem: state is inconsistent with the scene: " + what);
  };
  need(st.y.size() == total && st.vx.size() == total && st.vy.size() == total &&
           st.fx.size() == total && st.fy.size() == total && st.radius.size() == total &&
           st.mass.size() == total && st.species.size() == total && st.kind.size() == total,
       "per-particle arrays differ in length");
  need(std::fabs(st.lx - scene.lx) <= 1e-12 * scene.lx &&
           std::fabs(st.ly - scene.ly) <= 1e-12 * scene.ly,
       "box differs");
  n_mobile = st.count(Kind::Mobile);
  const std::int64_t n_wall = st.count(Kind::Wall);
  ni = static_cast<int>(st.count(Kind::Intruder));
  need(n_mobile == scene.n_small + scene.n_large, "mobile count " + std::to_string(n_mobile));
  need(n_wall == wall_count(scene), "wall count " + std::to_string(n_wall));
  need(ni == scene.n_intruders, "intruder count " + std::to_string(ni));
  for (std::size_t k = 0; k < total; ++k) {
    const auto expect = k < static_cast<std::size_t>(n_mobile)            ? Kind::Mobile
                        : k < static_cast<std::size_t>(n_mobile + n_wall) ? Kind::Wall
                                                                          : Kind::Intruder;
    need(st.kind[k] == static_cast<std::int32_t>(expect),
         "ids must be ordered mobile, wall, intruder");
  }
  need(st.intruder_image.size() == static_cast<std::size_t>(ni), "intruder_image size");
  const bool state_rot = !st.omega.empty();
  need(!state_rot || (st.omega.size() == total && st.torque.size() == total), "omega/torque size");

  lx = scene.lx;
  half_lx = 0.5 * lx;
  ly = scene.ly;
  half_ly = 0.5 * ly;
  n = static_cast<std::int32_t>(n_mobile + n_wall);
  const std::size_t un = static_cast<std::size_t>(n);
  x.assign(st.x.begin(), st.x.begin() + n);
  y.assign(st.y.begin(), st.y.begin() + n);
  vx.assign(st.vx.begin(), st.vx.begin() + n);
  vy.assign(st.vy.begin(), st.vy.begin() + n);
  fx.assign(st.fx.begin(), st.fx.begin() + n);
  fy.assign(st.fy.begin(), st.fy.begin() + n);
  radius.assign(st.radius.begin(), st.radius.begin() + n);
  mass.assign(st.mass.begin(), st.mass.begin() + n);
  species.assign(st.species.begin(), st.species.begin() + n);
  vhx.assign(un, 0.0);
  vhy.assign(un, 0.0);
  vpx.assign(un, 0.0);
  vpy.assign(un, 0.0);
  fixed.assign(un, 0);
  inv_mass.assign(un, 0.0);
  for (std::int32_t i = 0; i < n; ++i) {
    fixed[i] = i >= n_mobile ? 1 : 0;
    if (!fixed[i]) {
      need(st.mass[i] > 0, "mass of disk " + std::to_string(i));
      inv_mass[i] = 1.0 / st.mass[i];
    } else {
      vx[i] = vy[i] = 0.0;  // wall disks never move
    }
    max_disk_radius = std::max(max_disk_radius, radius[i]);
  }
  from_intruder_fx.assign(un, 0.0);
  from_intruder_fy.assign(un, 0.0);
  if (p.rotation) {
    omega.assign(un, 0.0);
    torque.assign(un, 0.0);
    if (state_rot) {
      std::copy(st.omega.begin(), st.omega.begin() + n, omega.begin());
      std::copy(st.torque.begin(), st.torque.begin() + n, torque.begin());
    }
    omh.assign(un, 0.0);
    omp.assign(un, 0.0);
    inv_inertia.assign(un, 0.0);
    for (std::int32_t i = 0; i < n; ++i)
      if (!fixed[i]) inv_inertia[i] = 2.0 / (mass[i] * radius[i] * radius[i]);
    from_intruder_ft.assign(un, 0.0);
    spin_sum.assign(un, 0.0);
  }
  for (int k = 0; k < ni; ++k) {
    const std::size_t g = un + k;
    ix.push_back(st.x[g]);
    iy.push_back(st.y[g]);
    ivx.push_back(st.vx[g]);
    ifx.push_back(st.fx[g]);
    ify.push_back(st.fy[g]);
    iradius.push_back(st.radius[g]);
    imass.push_back(st.mass[g]);
    need(st.mass[g] > 0, "intruder mass");
  }
  if (p.intruder_motion == IntruderMotion::RigidGroup)
    for (int k = 1; k < ni; ++k)
      need(ivx[k] == ivx[0], "rigid intruder group with different velocities");
  ivh.assign(ni, 0.0);
  ivp.assign(ni, 0.0);
  iimage = st.intruder_image;
  ifx_sum.assign(ni, 0.0);
  ify_sum.assign(ni, 0.0);
  ic.resize(ni);
  time = st.time;
  step = st.step;

  // Grid over the wall band; cells hold the largest disk-disk cutoff.
  const double min_cell = 2.0 * max_disk_radius + p.neighbor_skin;
  grid.setup(lx, -half_ly - max_disk_radius, half_ly + max_disk_radius, min_cell);
  if (lx < 2.0 * min_cell)
    throw std::invalid_argument("dem: lx = " + num(lx) + " d is below twice the neighbour cutoff");
  slots.assign(threads, ThreadSlot{});
  padded_gather =
      static_cast<std::int64_t>(n) > static_cast<std::int64_t>(p.padded_gather_min_disks) * threads;

  // Lists at the current positions, then the stored springs.
  rebuild_disks();
  rebuild_intruders();
  restore_springs(st.springs);
  if (!st.forces_valid) initial_forces();
}

// The one place the contact law and rotation are chosen: everything the
// step loop calls is compiled for both as template arguments.
void Simulation::Impl::advance(std::int64_t steps) {
  if (steps <= 0) return;
  with_contact_law(p.contact, [&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    if (p.rotation)
      advance_impl<true, Law>(steps);
    else
      advance_impl<false, Law>(steps);
  });
}

// Two barriers per step. The end of a step needs none: the next kick +
// drift of a thread reads only its own disks, which its own gather and kick
// just wrote (and the last thread moves the intruders in both), and every read of
// another thread's data comes after the next barrier. The watchdog flags
// are read after the barrier that follows their writing: the drift's and
// the previous step's kick's after the first, the pair forces' after the
// second, the last step's kick's after the parallel region.
template <bool kRot, class Law>
void Simulation::Impl::advance_impl(std::int64_t steps) {
  std::int64_t error_step = -1;  // the step to report, when the watchdog trips
  if (static_cast<int>(slots.size()) < threads) slots.assign(threads, ThreadSlot{});
  for (ThreadSlot& sl : slots) sl.overlap_flag = sl.drift_flag = sl.bad_flag = 0;
  double idisp_shared = 0.0;
#pragma omp parallel num_threads(threads)
  {
    const int nt = omp_get_num_threads();
    const int tid = omp_get_thread_num();
    // The shares of the last call stand while the team is the same (they
    // are recut at each list build): the threads' timing then goes on
    // across calls, which the samplers make every few steps.
#pragma omp single
    {
      if (share.size() != static_cast<std::size_t>(nt) + 1 || share.back() != n) compute_shares(nt);
      step_barrier.reset(nt);
    }
    std::int32_t i0 = share[tid], i1 = share[tid + 1];            // rows
    std::int32_t d0 = disk_share[tid], d1 = disk_share[tid + 1];  // disks
    ThreadSlot& slot = slots[tid];
    // Each thread's busy time for compute_shares (steady_clock, two
    // readings per phase; not needed with one thread).
    const bool timed = nt > 1;
    const auto since = [](std::chrono::steady_clock::time_point t0) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    for (std::int64_t s = 0; s < steps; ++s) {
      // A: kick + drift.
      auto t_phase =
          timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      kick_drift(d0, d1, slot, s > 0);
      if (tid == nt - 1) intruder_kick_drift(idisp_shared);
      if (timed) slot.busy_disks += since(t_phase);
      step_barrier.wait();
      // Watchdog: the previous step's second kick (`step` counts that step),
      // then this step's drift (step + 1 is the step being taken).
      int kick_flags = 0, drift_flags = 0;
      for (int t = 0; t < nt; ++t) {
        kick_flags |= slots[t].bad_flag;
        drift_flags |= slots[t].drift_flag;
      }
      if (ni > 0) {
        kick_flags |= !std::isfinite(ivx[0]);
        drift_flags |= !std::isfinite(ix[0]);
      }
      if (kick_flags || drift_flags) {
        if (tid == 0) error_step = kick_flags ? step : step + 1;
        break;
      }
      // B: list decisions (every thread computes the same ones). dmax is
      // the largest displacement since the contact list was drawn. Once a
      // disk may have moved half the contact skin, the list is drawn again,
      // from the candidate list if that still holds every pair within the
      // contact skin of touching (each disk moved less than half of
      // neighbor_skin - contact_skin since its build), else after a build.
      double maxd2 = 0.0;
      for (int t = 0; t < nt; ++t) maxd2 = std::max(maxd2, slots[t].max_disp2);
      const double dmax = std::sqrt(maxd2);
      const bool draw = 2.0 * dmax > contact_skin_now || !std::isfinite(dmax);
      const bool intruders_due =
          ni > 0 && idisp_shared + dmax + disp_at_intruder_build > p.intruder_skin;
      bool built = false;
      if (draw) {
#pragma omp single
        cand_disp = candidate_displacement();
        built = !std::isfinite(dmax) || !(2.0 * cand_disp <= p.neighbor_skin - contact_skin_now);
        if (built)
          rebuild_disks();  // also new shares (collective, ends in a barrier)
        else
          draw_contacts(false, dmax);  // collective
        i0 = share[tid];
        i1 = share[tid + 1];
        d0 = disk_share[tid];
        d1 = disk_share[tid + 1];
      }
      if (intruders_due || (ni > 0 && built)) {
#pragma omp single
        {
          const double keep = draw ? 0.0 : dmax;
          rebuild_intruders();
          disp_at_intruder_build = keep;
        }
      }
      // C + D: the pair forces and the intruder contacts of the thread's
      // share of rows.
      if (timed) t_phase = std::chrono::steady_clock::now();
      pair_forces<kRot, Law>(i0, i1, slot);
      slot.overlap_flag |= intruder_contacts<kRot, Law>(i0, i1);
      if (timed) slot.busy_rows += since(t_phase);
      step_barrier.wait();
      int overlap_flags = 0;
      for (int t = 0; t < nt; ++t) overlap_flags |= slots[t].overlap_flag;
      if (overlap_flags) {
        if (tid == 0) error_step = step + 1;
        break;
      }
      // E: gather + kick.
      if (timed) t_phase = std::chrono::steady_clock::now();
      gather_kick<kRot>(d0, d1, slot, slots.data(), nt, s + 1 < steps);
      if (tid == nt - 1) {
        intruder_totals();
        intruder_kick();
        ++step;
        time += dt;
      }
      if (timed) {
        slot.busy_disks += since(t_phase);
        slot.done_rows += static_cast<double>(row_timing.work[tid]);
        slot.done_disks += static_cast<double>(disk_timing.work[tid]);
        ++slot.timed_steps;
      }
    }
  }
  if (error_step < 0) {
    int kick_flags = 0;
    for (const ThreadSlot& sl : slots) kick_flags |= sl.bad_flag;
    if (ni > 0) kick_flags |= !std::isfinite(ivx[0]);
    if (kick_flags) error_step = step;
  }
  if (error_step >= 0) diagnose(error_step);
}

void Simulation::Impl::diagnose(std::int64_t at_step) const {
  // First particle (lowest id) with a problem, in a fixed order of causes.
  for (std::int32_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(vx[i]) ||
        !std::isfinite(vy[i]) || !std::isfinite(vhx[i]) || !std::isfinite(vhy[i]) ||
        !std::isfinite(fx[i]) || !std::isfinite(fy[i]))
      throw InstabilityError(at_step, i, "non-finite position, velocity or force (NaN/inf)");
  }
  for (int k = 0; k < ni; ++k)
    if (!std::isfinite(ix[k]) || !std::isfinite(ivx[k]) || !std::isfinite(ifx[k]))
      throw InstabilityError(at_step, n + k,
                             "non-finite intruder position, velocity or force (NaN/inf)");
  if (scene.walls)
    for (std::int32_t i = 0; i < n_mobile; ++i)
      if (std::fabs(y[i]) > half_ly)
        throw InstabilityError(
            at_step, i,
            "mobile disk crossed the wall line y = " + num(y[i] > 0 ? half_ly : -half_ly) +
                " (y = " + num(y[i]) + " d)");
  for (std::int32_t i = 0; i < n; ++i) {
    for (std::int32_t q = cand_list.row_start[i]; q < cand_list.row_start[i + 1]; ++q) {
      const std::int32_t j = cand_list.nbr[q];
      const double dx = minimum_image(x[i] - x[j], lx, half_lx), dy = y[i] - y[j];
      const double ov = radius[i] + radius[j] - std::sqrt(dx * dx + dy * dy);
      const double dmin = 2.0 * std::min(radius[i], radius[j]);
      if (ov > p.max_overlap_fraction * dmin)
        throw InstabilityError(at_step, i,
                               "overlap " + num(ov) + " d with particle " + std::to_string(j) +
                                   " exceeds " + num(p.max_overlap_fraction) +
                                   " of the smaller diameter " + num(dmin) + " d");
    }
  }
  for (int k = 0; k < ni; ++k) {
    for (const std::int32_t j : ic[k].cand) {
      const double dx = minimum_image(ix[k] - x[j], lx, half_lx), dy = iy[k] - y[j];
      const double ov = iradius[k] + radius[j] - std::sqrt(dx * dx + dy * dy);
      if (ov > p.max_overlap_fraction * 2.0 * radius[j])
        throw InstabilityError(at_step, j,
                               "overlap " + num(ov) + " d with intruder " + std::to_string(n + k) +
                                   " exceeds " + num(p.max_overlap_fraction) +
                                   " of the disk diameter " + num(2.0 * radius[j]) + " d");
    }
  }
  throw InstabilityError(at_step, -1, "watchdog tripped without a located cause");
}

void Simulation::Impl::initial_forces() {
  // Forces at the current state without advancing the springs: the
  // half-step velocities are zero (dxi = 0) and the full-step ones are v.
  vpx = vx;
  vpy = vy;
  std::fill(vhx.begin(), vhx.end(), 0.0);
  std::fill(vhy.begin(), vhy.end(), 0.0);
  for (int k = 0; k < ni; ++k) {
    ivp[k] = ivx[k];
    ivh[k] = 0.0;
  }
  if (p.rotation) {
    omp = omega;
    std::fill(omh.begin(), omh.end(), 0.0);
  }
  ThreadSlot slot;
  int flag = 0;
  auto body = [&](auto rot, const auto& law) {
    constexpr bool kRot = decltype(rot)::value;
    using Law = std::decay_t<decltype(law)>;
    pair_forces<kRot, Law>(0, n, slot);
    flag = intruder_contacts<kRot, Law>(0, n);
    intruder_totals();
    // Gather without kicking: reuse gather_kick on a copy of the velocities.
    std::vector<double> keep_vx = vx, keep_vy = vy, keep_om = omega;
    gather_kick<kRot>(0, n, slot, &slot, 1, false);
    vx = keep_vx;
    vy = keep_vy;
    if constexpr (kRot) omega = keep_om;
  };
  with_contact_law(p.contact, [&](const auto& law) {
    if (p.rotation)
      body(std::true_type{}, law);
    else
      body(std::false_type{}, law);
  });
}

// ------------------------------------------------------------------ public

Simulation::Simulation(const Scene& scene, const DynamicsParams& params, const State& state)
    : impl_(std::make_unique<Impl>(scene, params, state)) {}

Simulation::~Simulation() = default;

void Simulation::run(std::int64_t steps, const Progress& progress) {
  if (steps < 0) throw std::invalid_argument("dem: run() with a negative step count");
  const std::int64_t chunk = progress ? std::max<std::int64_t>(1, steps / 100) : steps;
  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t k = std::min(chunk, steps - done);
    impl_->advance(k);
    done += k;
    if (progress) progress(done, steps);
  }
}

void Simulation::run_sampled(std::int64_t steps, std::int64_t every,
                             const std::function<void(Simulation&)>& on_sample,
                             const Progress& progress) {
  if (every <= 0)
    throw std::invalid_argument("dem: sampling interval must be a positive step count");
  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t k = std::min(every, steps - done);
    impl_->advance(k);
    done += k;
    if (k == every && on_sample) on_sample(*this);
    if (progress) progress(done, steps);
  }
}

void Simulation::set_drag_force(double f) {
  if (!std::isfinite(f)) throw std::invalid_argument("dem: drag force must be finite");
  impl_->drag_force = f;
}
double Simulation::drag_force() const {
  return impl_->drag_force;
}

void Simulation::set_external_force(std::int64_t id, double fx, double fy) {
  Impl& m = *impl_;
  if (id < 0 || id >= m.n_mobile)
    throw std::invalid_argument("dem: external force on a particle that is not a mobile disk");
  if (!m.has_external) {
    m.ext_fx.assign(m.n, 0.0);
    m.ext_fy.assign(m.n, 0.0);
    m.has_external = true;
  }
  m.ext_fx[id] = fx;
  m.ext_fy[id] = fy;
}

void Simulation::stop_intruders() {
  for (auto& v : impl_->ivx) v = 0.0;
}

double Simulation::time() const {
  return impl_->time;
}
std::int64_t Simulation::step_count() const {
  return impl_->step;
}
double Simulation::dt() const {
  return impl_->dt;
}
int Simulation::n_intruders() const {
  return impl_->ni;
}
std::int64_t Simulation::n_mobile() const {
  return impl_->n_mobile;
}
double Simulation::intruder_x(int k) const {
  return impl_->ix.at(k) + static_cast<double>(impl_->iimage.at(k)) * impl_->lx;
}
double Simulation::intruder_vx(int k) const {
  return impl_->ivx.at(k);
}
double Simulation::intruder_fx(int k) const {
  return impl_->ifx.at(k);
}
double Simulation::intruder_fy(int k) const {
  return impl_->ify.at(k);
}
std::int64_t Simulation::neighbor_pairs() const {
  return static_cast<std::int64_t>(impl_->near_pairs) + impl_->far_pairs;
}

std::int64_t Simulation::candidate_pairs() const {
  return static_cast<std::int64_t>(impl_->cand_list.pairs());
}
std::int64_t Simulation::near_pairs() const {
  return impl_->near_pairs;
}

std::int64_t Simulation::far_pair_contacts() const {
  std::int64_t total = 0;
  for (const auto& sl : impl_->slots) total += sl.far_contacts;
  return total;
}

std::int64_t Simulation::contact_list_draws() const {
  return impl_->draws;
}

std::int64_t Simulation::neighbor_rebuilds() const {
  return impl_->rebuilds;
}

IntruderSample Simulation::sample_intruders() {
  Impl& m = *impl_;
  IntruderSample s;
  s.time = m.time;
  s.steps_averaged = m.isum_steps;
  for (int k = 0; k < m.ni; ++k) {
    s.x.push_back(intruder_x(k));
    s.vx.push_back(m.ivx[k]);
    s.fx.push_back(m.ifx[k]);
    s.fy.push_back(m.ify[k]);
    const double c = m.isum_steps > 0 ? 1.0 / static_cast<double>(m.isum_steps) : 0.0;
    s.fx_mean.push_back(m.isum_steps > 0 ? m.ifx_sum[k] * c : m.ifx[k]);
    s.fy_mean.push_back(m.isum_steps > 0 ? m.ify_sum[k] * c : m.ify[k]);
    m.ifx_sum[k] = 0.0;
    m.ify_sum[k] = 0.0;
  }
  m.isum_steps = 0;
  return s;
}

double Simulation::kinetic_energy() const {
  const Impl& m = *impl_;
  double e = 0.0;
  for (std::int32_t i = 0; i < m.n_mobile; ++i) {
    e += 0.5 * m.mass[i] * (m.vx[i] * m.vx[i] + m.vy[i] * m.vy[i]);
    if (m.p.rotation) e += 0.25 * m.mass[i] * m.radius[i] * m.radius[i] * m.omega[i] * m.omega[i];
  }
  for (int k = 0; k < m.ni; ++k) e += 0.5 * m.imass[k] * m.ivx[k] * m.ivx[k];
  return e;
}

double Simulation::max_overlap() const {
  double best = 0.0;
  for (const ContactRecord& c : contacts()) best = std::max(best, c.overlap);
  return best;
}

State Simulation::state() const {
  const Impl& m = *impl_;
  State s;
  s.lx = m.scene.lx;
  s.ly = m.scene.ly;
  s.time = m.time;
  s.step = m.step;
  s.forces_valid = true;
  s.x = m.x;
  s.y = m.y;
  s.vx = m.vx;
  s.vy = m.vy;
  s.fx = m.fx;
  s.fy = m.fy;
  s.radius = m.radius;
  s.mass = m.mass;
  s.species = m.species;
  s.kind.assign(m.n, static_cast<std::int32_t>(Kind::Mobile));
  for (std::int32_t i = static_cast<std::int32_t>(m.n_mobile); i < m.n; ++i)
    s.kind[i] = static_cast<std::int32_t>(Kind::Wall);
  if (m.p.rotation) {
    s.omega = m.omega;
    s.torque = m.torque;
  }
  for (int k = 0; k < m.ni; ++k) {
    s.x.push_back(m.ix[k]);
    s.y.push_back(m.iy[k]);
    s.vx.push_back(m.ivx[k]);
    s.vy.push_back(0.0);
    s.fx.push_back(m.ifx[k]);
    s.fy.push_back(m.ify[k]);
    s.radius.push_back(m.iradius[k]);
    s.mass.push_back(m.imass[k]);
    s.species.push_back(static_cast<std::int32_t>(Species::Intruder));
    s.kind.push_back(static_cast<std::int32_t>(Kind::Intruder));
    if (m.p.rotation) {
      s.omega.push_back(0.0);
      s.torque.push_back(0.0);
    }
  }
  s.intruder_image = m.iimage;
  for (std::int32_t i = 0; i < m.n; ++i)
    for (std::int32_t q = m.cand_list.row_start[i]; q < m.cand_list.row_start[i + 1]; ++q)
      if (m.spring(q) != 0.0) s.springs.push_back({i, m.cand_list.nbr[q], m.spring(q)});
  for (int k = 0; k < m.ni; ++k)
    for (std::size_t q = 0; q < m.ic[k].cand.size(); ++q)
      if (m.ic[k].xi[q] != 0.0) s.springs.push_back({m.ic[k].cand[q], m.n + k, m.ic[k].xi[q]});
  std::sort(s.springs.begin(), s.springs.end(),
            [](const TangentialSpring& a, const TangentialSpring& b) {
              return a.i != b.i ? a.i < b.i : a.j < b.j;
            });
  return s;
}

std::vector<ContactRecord> Simulation::contacts() const {
  const Impl& m = *impl_;
  std::vector<ContactRecord> out;
  auto fill = [&](ContactRecord& c, double dx, double dy, double rc, double cfx, double cfy,
                  double cxi) {
    const double r = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / r, ny = dy / r;
    c.branch_x = dx;
    c.branch_y = dy;
    c.fx = cfx;
    c.fy = cfy;
    c.fn = cfx * nx + cfy * ny;
    c.ft = cfx * -ny + cfy * nx;
    c.overlap = rc - r;
    c.xi = cxi;
    c.sliding = std::fabs(c.ft) >= m.p.contact.mu * std::max(c.fn, 0.0) * (1.0 - 1e-9);
  };
  for (std::int32_t i = 0; i < m.n; ++i) {
    for (std::int32_t q = m.cand_list.row_start[i]; q < m.cand_list.row_start[i + 1]; ++q) {
      const std::int32_t e = m.cand_slot[q];
      if (e == m.near_pairs + m.far_pairs) continue;  // out of the contact list: open
      const std::int32_t j = m.cand_list.nbr[q];
      const double dx = minimum_image(m.x[i] - m.x[j], m.lx, m.half_lx), dy = m.y[i] - m.y[j];
      const double rc = m.radius[i] + m.radius[j];
      if (dx * dx + dy * dy >= rc * rc) continue;
      ContactRecord c;
      c.i = i;
      c.j = j;
      fill(c, dx, dy, rc, m.pfx[e], m.pfy[e], m.spring(q));
      out.push_back(c);
    }
  }
  for (int k = 0; k < m.ni; ++k) {
    const auto& ck = m.ic[k];
    for (std::size_t q = 0; q < ck.cand.size(); ++q) {
      const std::int32_t j = ck.cand[q];
      const double dx = minimum_image(m.ix[k] - m.x[j], m.lx, m.half_lx), dy = m.iy[k] - m.y[j];
      const double rc = m.iradius[k] + m.radius[j];
      if (dx * dx + dy * dy >= rc * rc) continue;
      ContactRecord c;
      c.i = m.n + k;
      c.j = j;
      fill(c, dx, dy, rc, ck.fx[q], ck.fy[q], ck.xi[q]);
      out.push_back(c);
    }
  }
  return out;
}

void Simulation::positions(std::vector<double>& px, std::vector<double>& py) const {
  const Impl& m = *impl_;
  px = m.x;
  py = m.y;
  for (int k = 0; k < m.ni; ++k) {
    px.push_back(m.ix[k]);
    py.push_back(m.iy[k]);
  }
}

}  // namespace granudrag::dem
