// The pair kernel (design essay in simulation.cpp; the contact law of
// Eqs. 2-3 in contact_law.h): phase C, the flat loop over the near list's
// pairs of a thread's rows, branch-free (touching and sliding are mask
// selects), then the far block's pairs, tested for contact and evaluated
// only where they touch. One result per pair, into the pair arrays, whoever
// computes it.
#include "dem/simulation_impl.h"

namespace granudrag::dem {

template <bool kRot, class Law>
int disk_pair_loop(std::int32_t q0, std::int32_t q1, const std::int32_t* __restrict own,
                   const std::int32_t* __restrict nb, const double* __restrict X,
                   const double* __restrict Y, const double* __restrict R,
                   const double* __restrict VPX, const double* __restrict VPY,
                   const double* __restrict VHX, const double* __restrict VHY,
                   const double* __restrict OMP, const double* __restrict OMH,
                   double* __restrict pxi, double* __restrict ofx, double* __restrict ofy,
                   double* __restrict oft, const Law lw, const double box, const double half_box,
                   const double h, const double limit) {
  int flag = 0;
  std::int32_t q = q0;
  if constexpr (!kVectorisedLoops) {
    // Portable build: two pairs per iteration on Lane2, operands loaded lane
    // by lane; the last odd pair falls to the one-pair loop below.
    for (; q + 1 < q1; q += 2) {
      const std::int32_t i0 = own[q], i1 = own[q + 1], j0 = nb[q], j1 = nb[q + 1];
      Lane2 ri, rj;
      const PairInput<Lane2> in = disk_pair_input<kRot, Law::kUsesEffectiveRadius>(
          [&](const double* a) {
            return Lane2{a[i0], a[i1]};
          },
          [&](const double* a) {
            return Lane2{a[j0], a[j1]};
          },
          X, Y, R, VPX, VPY, VHX, VHY, OMP, OMH, box, half_box, ri, rj);
      Lane2 xi = {pxi[q], pxi[q + 1]};
      PairOutput<Lane2> o;
      evaluate_pair(lw, in, h, xi, o);
      pxi[q] = xi[0];
      pxi[q + 1] = xi[1];
      ofx[q] = o.fx[0];
      ofx[q + 1] = o.fx[1];
      ofy[q] = o.fy[0];
      ofy[q + 1] = o.fy[1];
      if constexpr (kRot) {
        oft[q] = o.ft[0];
        oft[q + 1] = o.ft[1];
      }
      flag |= any_lane(o.overlap > limit * select(ri < rj, ri, rj));
    }
  }
  for (; q < q1; ++q) {
    const std::int32_t i = own[q], j = nb[q];
    double ri, rj;
    const PairInput<double> in = disk_pair_input<kRot, Law::kUsesEffectiveRadius>(
        [&](const double* a) { return a[i]; }, [&](const double* a) { return a[j]; }, X, Y, R, VPX,
        VPY, VHX, VHY, OMP, OMH, box, half_box, ri, rj);
    if constexpr (!kVectorisedLoops) {
      // One pair at a time: an open pair is zero force and a zero spring,
      // without the square root and division (the values evaluate_pair
      // selects).
      if (in.dx * in.dx + in.dy * in.dy >= in.rc * in.rc) {
        pxi[q] = 0.0;
        ofx[q] = 0.0;
        ofy[q] = 0.0;
        if constexpr (kRot) oft[q] = 0.0;
        continue;
      }
    }
    PairOutput o;
    evaluate_pair(lw, in, h, pxi[q], o);
    ofx[q] = o.fx;
    ofy[q] = o.fy;
    if constexpr (kRot) oft[q] = o.ft;
    flag |= o.overlap > limit * select(ri < rj, ri, rj);
  }
  return flag;
}

// Whether disks i and j touch: the test of evaluate_pair, on the same
// operands in the same order.
[[gnu::always_inline]] inline bool disks_touch(std::int32_t i, std::int32_t j,
                                               const double* __restrict X,
                                               const double* __restrict Y,
                                               const double* __restrict R, const double box,
                                               const double half_box) {
  const double dx = minimum_image(X[i] - X[j], box, half_box), dy = Y[i] - Y[j];
  const double rc = R[i] + R[j];
  return dx * dx + dy * dy < rc * rc;
}

// hit[k] for the far pairs of slots [k0, k1): 1 where the pair touches or
// touched at the last test (live), else 0; returns whether any is 1
// (nearly never). A flat pass over three operands per disk and no branch
// (the x86-64-v3 build vectorises it).
std::int32_t test_far_pairs(std::int32_t k0, std::int32_t k1, const std::int32_t* __restrict own,
                            const std::int32_t* __restrict nb, const std::int32_t* __restrict live,
                            std::int32_t* __restrict hit, const double* __restrict X,
                            const double* __restrict Y, const double* __restrict R,
                            const double box, const double half_box) {
  std::int32_t any = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    const std::int32_t h =
        static_cast<std::int32_t>(disks_touch(own[k], nb[k], X, Y, R, box, half_box)) | live[k];
    hit[k] = h;
    any |= h;
  }
  return any;
}

// The pairs of rows [i0, i1), the disks of the calling thread's share: the
// near list's over the flat pair loop, then the far block's. Each pair's
// result does not depend on who computes it.
template <bool kRot, class Law>
void Simulation::Impl::pair_forces(std::int32_t i0, std::int32_t i1, ThreadSlot& slot) {
  const std::int32_t q0 = near.row_start[i0], q1 = near.row_start[i1];
  slot.overlap_flag = disk_pair_loop<kRot, Law>(
      q0, q1, near.owner.data(), near.nbr.data(), x.data(), y.data(), radius.data(), vpx.data(),
      vpy.data(), vhx.data(), vhy.data(), kRot ? omp.data() : nullptr, kRot ? omh.data() : nullptr,
      near_xi.data(), pfx.data(), pfy.data(), kRot ? pft.data() : nullptr, contact_law<Law>(), lx,
      half_lx, dt, overlap_limit);
  slot.overlap_flag |= far_pair_forces<kRot, Law>(far.row_start[i0], far.row_start[i1], slot);
}

// The far pairs of slots [k0, k1). Open at the draw, nearly all stay open
// until the next one, with zero spring and forces (as the pair loop would
// leave them): a pass tests them all, and only where one touches, or
// touched at the last test, are they evaluated one by one by the pair loop
// itself (the same arithmetic: an open pair's spring and forces become
// zero). The touching ones are noted for the gather (gather_all_pairs).
template <bool kRot, class Law>
int Simulation::Impl::far_pair_forces(std::int32_t k0, std::int32_t k1, ThreadSlot& slot) {
  slot.far_touching.clear();
  const Law law = contact_law<Law>();
  if (k0 >= k1 || !test_far_pairs(k0, k1, far.owner.data(), far.nbr.data(), far_live.data(),
                                  far_hit.data(), x.data(), y.data(), radius.data(), lx, half_lx))
    return 0;
  int flag = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    // Four flags at a time: nearly all are 0.
    if (k + 4 <= k1) {
      std::uint64_t four[2];
      std::memcpy(four, &far_hit[k], sizeof four);
      if ((four[0] | four[1]) == 0) {
        k += 3;
        continue;
      }
    }
    if (!far_hit[k]) continue;
    const bool touching =
        disks_touch(far.owner[k], far.nbr[k], x.data(), y.data(), radius.data(), lx, half_lx);
    flag |= disk_pair_loop<kRot, Law>(
        k, k + 1, far.owner.data(), far.nbr.data(), x.data(), y.data(), radius.data(), vpx.data(),
        vpy.data(), vhx.data(), vhy.data(), kRot ? omp.data() : nullptr,
        kRot ? omh.data() : nullptr, far_xi.data(), pfx.data() + near_pairs,
        pfy.data() + near_pairs, kRot ? pft.data() + near_pairs : nullptr, law, lx, half_lx, dt,
        overlap_limit);
    far_live[k] = touching ? 1 : 0;
    if (touching) slot.far_touching.push_back(k);
  }
  slot.far_contacts += static_cast<std::int64_t>(slot.far_touching.size());
  return flag;
}

#define GRANUDRAG_PAIR_FORCES(kRot, Law)                                                           \
  template void Simulation::Impl::pair_forces<kRot, Law>(std::int32_t, std::int32_t, ThreadSlot&); \
  template int Simulation::Impl::far_pair_forces<kRot, Law>(std::int32_t, std::int32_t,            \
                                                            ThreadSlot&);
#define GRANUDRAG_PAIR_FORCES_OF(Law) \
  GRANUDRAG_PAIR_FORCES(true, Law) GRANUDRAG_PAIR_FORCES(false, Law)
GRANUDRAG_CONTACT_LAWS(GRANUDRAG_PAIR_FORCES_OF)
#undef GRANUDRAG_PAIR_FORCES_OF
#undef GRANUDRAG_PAIR_FORCES

}  // namespace granudrag::dem
