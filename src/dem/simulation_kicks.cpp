// The kicks (design essay in simulation.cpp): phase A, the first half kick
// with the implicit bottom friction and the drift of a thread's disks; phase
// E, the gather of each disk's pair forces in ascending partner id (over the
// near list, or over fixed slots in a large system) and the second half kick,
// with the next step's first kick from the same forces.
#include "dem/simulation_impl.h"

namespace granudrag::dem {

void Simulation::Impl::kick_drift(std::int32_t i0, std::int32_t i1, ThreadSlot& slot,
                                  bool predicted) {
  const std::int32_t i_end = mobile_end(i0, i1);
  std::int64_t maxbits = 0;
  int bad = 0;
  auto run = [&](auto pred) {
    dispatch_kick(p.bottom_friction, has_external, [&](auto law, auto ext) {
      const auto [a, b] = split_lanes(i0, i_end, [&](auto v, std::int32_t j0, std::int32_t j1) {
        return kick_drift_loop<decltype(law)::value, decltype(ext)::value, decltype(pred)::value,
                               decltype(v)>(
            j0, j1, fx.data(), fy.data(), ext_fx.data(), ext_fy.data(), inv_mass.data(), vx.data(),
            vy.data(), vhx.data(), vhy.data(), vpx.data(), vpy.data(), x.data(), y.data(),
            xref.data(), yref.data(), hdt, dt, mu_g, lx, half_lx, scene.walls, half_ly, bad);
      });
      maxbits = std::max(a, b);
    });
  };
  if (predicted)
    run(std::true_type{});
  else
    run(std::false_type{});
  slot.drift_flag = bad;
  if (p.rotation && !predicted) {
    for (std::int32_t i = i0; i < i_end; ++i) {
      const double a = torque[i] * inv_inertia[i];
      omh[i] = omega[i] + hdt * a;
      omp[i] = omh[i] + hdt * a;
    }
  }
  slot.max_disp2 = std::bit_cast<double>(maxbits);
}

// The gathered pair forces of disks [i0, i1): per disk the sums of -fx,
// -fy, +ft over its partner pairs (ascending owner), then of +fx, +fy, +ft
// over its own row, in that order: the sum order does not depend on who
// computes it. Two forms with the same bits:
// * gather_loops runs over the list, two loops per disk. Their exits vary
//   from disk to disk; the branch predictor learns the sequence of a few
//   thousand disks from step to step (the list changes only at a draw), but
//   not that of more, and then mispredicts at nearly every disk: about 10 ns
//   more per disk beyond a share of about 12000 disks (docs/performance.md,
//   "The gather of a large system").
// * gather_padded reads the kGatherWidth slots of GatherSlots, with no
//   branch but the rare one for a disk with more pairs. The (fx, fy) of a
//   pair enter as one two-lane add, negated by the sign mask for a partner
//   pair (a - b is a + (-b) exactly); the padding adds +0.0, which changes no
//   sum (a sum that starts at +0.0 is never -0.0). It reads more than the
//   loops do, and is slower than they are while the predictor holds the
//   sequence.
// The gathered pair forces of disk i over the pairs of `list`, in the
// gather's order: its partner pairs (ascending owner), negated, then its own
// row. slot(q) is the pair-force slot of list pair q. The one sum both
// gathers over lists run, so their orders cannot differ.
template <bool kRot, class Slot>
[[gnu::always_inline]] inline void gather_disk(std::int32_t i, const HalfList& list, Slot slot,
                                               const double* __restrict PFX,
                                               const double* __restrict PFY,
                                               const double* __restrict PFT, double* __restrict fx,
                                               double* __restrict fy, double* __restrict st) {
  const std::int32_t* rs = list.row_start.data();
  const std::int32_t* is = list.in_start.data();
  const std::int32_t* ip = list.in_pair.data();
  double sx = 0.0, sy = 0.0, t = 0.0;
  for (std::int32_t q = is[i]; q < is[i + 1]; ++q) {
    const std::int32_t e = slot(ip[q]);
    sx -= PFX[e];
    sy -= PFY[e];
    if constexpr (kRot) t += PFT[e];
  }
  for (std::int32_t q = rs[i]; q < rs[i + 1]; ++q) {
    const std::int32_t e = slot(q);
    sx += PFX[e];
    sy += PFY[e];
    if constexpr (kRot) t += PFT[e];
  }
  fx[i] = sx;
  fy[i] = sy;
  if constexpr (kRot) st[i] = t;
}

template <bool kRot>
void gather_loops(std::int32_t i0, std::int32_t i1, const HalfList& list,
                  const double* __restrict PFX, const double* __restrict PFY,
                  const double* __restrict PFT, double* __restrict fx, double* __restrict fy,
                  double* __restrict st) {
  for (std::int32_t i = i0; i < i1; ++i)
    gather_disk<kRot>(
        i, list, [](std::int32_t q) { return q; }, PFX, PFY, PFT, fx, fy, st);
}

template <bool kRot>
void gather_padded(std::int32_t i0, std::int32_t i1, const HalfList& list, const GatherSlots& slots,
                   const double* __restrict PFX, const double* __restrict PFY,
                   const double* __restrict PFT, double* __restrict fx, double* __restrict fy,
                   double* __restrict st) {
  const std::int32_t* __restrict const slot = slots.pair.data();
  const std::uint8_t* __restrict const partner = slots.partner.data();
  const std::uint8_t* __restrict const total = slots.total.data();
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::int32_t* const mine = slot + static_cast<std::size_t>(i) * kGatherWidth;
    const Mask2* const sign = kPartnerSign.mask[partner[i]];
    Lane2 sxy = {0.0, 0.0};
    double t = 0.0;
#pragma GCC unroll 8
    for (int k = 0; k < kGatherWidth; ++k) {
      const std::int32_t pp = mine[k];
      const Lane2 f = {PFX[pp], PFY[pp]};
      sxy += reinterpret_cast<Lane2>(reinterpret_cast<Mask2>(f) ^ sign[k]);
      if constexpr (kRot) t += PFT[pp];
    }
    if (total[i] > kGatherWidth) [[unlikely]] {
      // The rest in the same order, from the list.
      const std::int32_t a = list.in_start[i], a_end = list.in_start[i + 1];
      for (std::int32_t q = a + kGatherWidth; q < a_end; ++q) {
        const std::int32_t pp = list.in_pair[q];
        sxy -= Lane2{PFX[pp], PFY[pp]};
        if constexpr (kRot) t += PFT[pp];
      }
      const std::int32_t skip = std::max<std::int32_t>(0, kGatherWidth - (a_end - a));
      for (std::int32_t pp = list.row_start[i] + skip; pp < list.row_start[i + 1]; ++pp) {
        sxy += Lane2{PFX[pp], PFY[pp]};
        if constexpr (kRot) t += PFT[pp];
      }
    }
    fx[i] = sxy[0];
    fy[i] = sxy[1];
    if constexpr (kRot) st[i] = t;
  }
}

// The gathered pair forces of disk i over every pair of the contact list,
// near and far, in the gather's order: for a disk with a touching far
// pair, whose sum the near list's gather lacks (every other far pair adds
// +0.0, which changes no sum).
template <bool kRot>
void Simulation::Impl::gather_all_pairs(std::int32_t i) {
  const std::int32_t* slot = cand_slot.data();
  gather_disk<kRot>(
      i, cand_list, [slot](std::int32_t q) { return slot[q]; }, pfx.data(), pfy.data(),
      kRot ? pft.data() : nullptr, fx.data(), fy.data(), kRot ? spin_sum.data() : nullptr);
}

template <bool kRot>
void Simulation::Impl::gather_kick(std::int32_t i0, std::int32_t i1, ThreadSlot& slot,
                                   const ThreadSlot* team, int team_size, bool ahead) {
  const double* PFX = pfx.data();
  const double* PFY = pfy.data();
  const double* PFT = kRot ? pft.data() : nullptr;
  double* ST = kRot ? spin_sum.data() : nullptr;
  // Gather: per disk, in ascending partner id (pairs where it is j, then
  // its own row), then the intruder contacts. Wall disks too (their forces
  // are reported).
  if (padded_gather)
    gather_padded<kRot>(i0, i1, near, gather_slots, PFX, PFY, PFT, fx.data(), fy.data(), ST);
  else
    gather_loops<kRot>(i0, i1, near, PFX, PFY, PFT, fx.data(), fy.data(), ST);
  // The disks of touching far pairs again, over all their pairs.
  for (int t = 0; t < team_size; ++t)
    for (const std::int32_t k : team[t].far_touching)
      for (const std::int32_t d : {far.owner[k], far.nbr[k]})
        if (d >= i0 && d < i1) gather_all_pairs<kRot>(d);
  // Then the intruder contacts, at the candidates only: elsewhere the sum
  // they add is +0.0, and adding +0.0 changes no sum (a gathered sum starts
  // at +0.0 and so is never -0.0). A disk listed by two intruders takes its
  // total at the first and +0.0 at the second.
  for (int k = 0; k < ni; ++k) {
    const std::vector<std::int32_t>& cand = ic[k].cand;
    for (auto it = std::lower_bound(cand.begin(), cand.end(), i0); it != cand.end() && *it < i1;
         ++it) {
      const std::int32_t j = *it;
      fx[j] += from_intruder_fx[j];
      fy[j] += from_intruder_fy[j];
      from_intruder_fx[j] = 0.0;
      from_intruder_fy[j] = 0.0;
      if constexpr (kRot) {
        ST[j] += from_intruder_ft[j];
        from_intruder_ft[j] = 0.0;
      }
    }
  }
  // Kick the mobile disks among them.
  const std::int32_t i_end = mobile_end(i0, i1);
  int bad = 0;
  auto run = [&](auto ah) {
    dispatch_kick(p.bottom_friction, has_external, [&](auto law, auto ext) {
      const auto [a, b] =
          split_wide_lanes(i0, i_end, [&](auto v, std::int32_t j0, std::int32_t j1) {
            return kick_loop<decltype(law)::value, decltype(ext)::value, kRot, decltype(ah)::value,
                             decltype(v)>(
                j0, j1, fx.data(), fy.data(), ST, ext_fx.data(), ext_fy.data(), inv_mass.data(),
                vhx.data(), vhy.data(), vpx.data(), vpy.data(), vx.data(), vy.data(), radius.data(),
                kRot ? omh.data() : nullptr, kRot ? omp.data() : nullptr,
                kRot ? inv_inertia.data() : nullptr, kRot ? torque.data() : nullptr,
                kRot ? omega.data() : nullptr, hdt, mu_g);
          });
      bad = a | b;
    });
  };
  if (ahead)
    run(std::true_type{});
  else
    run(std::false_type{});
  slot.bad_flag = bad;
}

template void Simulation::Impl::gather_all_pairs<true>(std::int32_t);
template void Simulation::Impl::gather_all_pairs<false>(std::int32_t);
template void Simulation::Impl::gather_kick<true>(std::int32_t, std::int32_t, ThreadSlot&,
                                                  const ThreadSlot*, int, bool);
template void Simulation::Impl::gather_kick<false>(std::int32_t, std::int32_t, ThreadSlot&,
                                                   const ThreadSlot*, int, bool);

}  // namespace granudrag::dem
