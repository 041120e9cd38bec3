// Intruders (design essay in simulation.cpp): their candidate lists, their
// contacts with the disks (phase D: Intruder k is "i" of each pair, the disk
// gets the negative force, summed over k in order), the total force on each,
// and their motion (rigid group or independent, along x only, no bottom
// friction).
#include "dem/simulation_impl.h"

namespace granudrag::dem {

// Serial (called inside `omp single` or outside any team). Uses the grid
// binned at the last disk rebuild or re-bins it.
void Simulation::Impl::rebuild_intruders() {
  if (ni == 0) return;
  grid.bin(x.data(), y.data(), n);
  const DiskArrays d = arrays();
  for (int k = 0; k < ni; ++k) {
    IntruderContacts& c = ic[k];
    std::swap(c.cand, c.cand_old);
    std::swap(c.xi, c.xi_old);
    collect_candidates(grid, d, ix[k], iy[k], iradius[k], max_disk_radius, p.intruder_skin, c.cand);
    c.xi.assign(c.cand.size(), 0.0);
    std::size_t a = 0;
    for (std::size_t b = 0; b < c.cand.size() && a < c.cand_old.size(); ++b) {
      while (a < c.cand_old.size() && c.cand_old[a] < c.cand[b]) ++a;
      if (a < c.cand_old.size() && c.cand_old[a] == c.cand[b]) c.xi[b] = c.xi_old[a];
    }
    c.fx.assign(c.cand.size(), 0.0);
    c.fy.assign(c.cand.size(), 0.0);
    if (p.rotation) c.ft.assign(c.cand.size(), 0.0);
  }
  ixref = ix;
  disp_at_intruder_build = 0.0;
}

double Simulation::Impl::intruder_acceleration(int k) const {
  if (p.intruder_motion == IntruderMotion::RigidGroup) {
    double f = 0.0, m = 0.0;
    for (int q = 0; q < ni; ++q) {
      f += ifx[q] + drag_force;
      m += imass[q];
    }
    return f / m;
  }
  return (ifx[k] + drag_force) / imass[k];
}

void Simulation::Impl::intruder_kick_drift(double& idisp) {
  idisp = 0.0;
  for (int k = 0; k < ni; ++k) {
    const double a = intruder_acceleration(k);
    ivh[k] = ivx[k] + hdt * a;
    ivp[k] = ivh[k] + hdt * a;
    double xn = ix[k] + dt * ivh[k];
    if (xn >= half_lx) {
      xn -= lx;
      ++iimage[k];
    } else if (xn < -half_lx) {
      xn += lx;
      --iimage[k];
    }
    ix[k] = xn;
    if (!ixref.empty())
      idisp = std::max(idisp, std::fabs(minimum_image(xn - ixref[k], lx, half_lx)));
  }
}

// The intruder contacts of the disks [i0, i1) (a thread's share: the
// candidates are sorted by id, so that is a contiguous range of each list).
// Intruder k is "i" of each pair (n points from the disk to the intruder
// centre); the disk receives the negative force, accumulated over the
// intruders in the order k = 0, 1, ... as when one thread does all.
template <bool kRot, class Law>
int Simulation::Impl::intruder_contacts(std::int32_t i0, std::int32_t i1) {
  const Law law = contact_law<Law>();
  int overlap_flag = 0;
  for (int k = 0; k < ni; ++k) {
    IntruderContacts& c = ic[k];
    const double R = iradius[k];
    const auto q0 = static_cast<std::size_t>(std::lower_bound(c.cand.begin(), c.cand.end(), i0) -
                                             c.cand.begin());
    const auto q1 = static_cast<std::size_t>(std::lower_bound(c.cand.begin(), c.cand.end(), i1) -
                                             c.cand.begin());
    for (std::size_t q = q0; q < q1; ++q) {
      const std::int32_t j = c.cand[q];
      PairInput in;
      in.dx = minimum_image(ix[k] - x[j], lx, half_lx);
      in.dy = iy[k] - y[j];
      in.rc = R + radius[j];
      in.dvx = ivp[k] - vpx[j];
      in.dvy = -vpy[j];
      in.dhx = ivh[k] - vhx[j];
      in.dhy = -vhy[j];
      if constexpr (kRot) {
        in.spin_full = radius[j] * omp[j];
        in.spin_half = radius[j] * omh[j];
      } else {
        in.spin_full = 0.0;
        in.spin_half = 0.0;
      }
      if constexpr (Law::kUsesEffectiveRadius) in.r_eff = R * radius[j] / in.rc;
      PairOutput o;
      if (evaluate_pair(law, in, dt, c.xi[q], o)) {
        c.fx[q] = o.fx;
        c.fy[q] = o.fy;
        if constexpr (kRot) c.ft[q] = o.ft;
        if (o.overlap > overlap_limit * radius[j]) overlap_flag = 1;
      } else {
        c.fx[q] = 0.0;
        c.fy[q] = 0.0;
        if constexpr (kRot) c.ft[q] = 0.0;
      }
      from_intruder_fx[j] -= c.fx[q];
      from_intruder_fy[j] -= c.fy[q];
      if constexpr (kRot) from_intruder_ft[j] += c.ft[q];
    }
  }
  return overlap_flag;
}

// Contact force on each intruder: the sum over its candidates in list
// order. Serial, after every share's intruder_contacts.
void Simulation::Impl::intruder_totals() {
  for (int k = 0; k < ni; ++k) {
    const IntruderContacts& c = ic[k];
    double sx = 0.0, sy = 0.0;
    for (std::size_t q = 0; q < c.cand.size(); ++q) {
      sx += c.fx[q];
      sy += c.fy[q];
    }
    ifx[k] = sx;
    ify[k] = sy;
  }
}

void Simulation::Impl::intruder_kick() {
  for (int k = 0; k < ni; ++k) ivx[k] = ivh[k] + hdt * intruder_acceleration(k);
  for (int k = 0; k < ni; ++k) {
    ifx_sum[k] += ifx[k];
    ify_sum[k] += ify[k];
  }
  ++isum_steps;
}

#define GRANUDRAG_INTRUDER_CONTACTS(Law)                                                   \
  template int Simulation::Impl::intruder_contacts<true, Law>(std::int32_t, std::int32_t); \
  template int Simulation::Impl::intruder_contacts<false, Law>(std::int32_t, std::int32_t);
GRANUDRAG_CONTACT_LAWS(GRANUDRAG_INTRUDER_CONTACTS)
#undef GRANUDRAG_INTRUDER_CONTACTS

}  // namespace granudrag::dem
