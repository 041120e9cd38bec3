// Contact lists (design essay in simulation.cpp): the candidate pairs drawn
// at each neighbour rebuild, split into the near list (pairs that may touch
// before the next draw, run by the flat pair loop) and the far block (tested
// for contact before they are evaluated); the tangential springs carried
// across draws by pair; the contact skin chosen from how far disks move.
#include "dem/simulation_impl.h"

namespace granudrag::dem {

void Simulation::Impl::restore_springs(const std::vector<TangentialSpring>& springs) {
  for (const TangentialSpring& c : springs) {
    bool placed = false;
    if (c.j < n) {
      const auto b = cand_list.nbr.begin() + cand_list.row_start[c.i],
                 e = cand_list.nbr.begin() + cand_list.row_start[c.i + 1];
      const auto it = std::lower_bound(b, e, static_cast<std::int32_t>(c.j));
      const std::int32_t slot =
          it != e && *it == c.j ? cand_slot[it - cand_list.nbr.begin()] : near_pairs + far_pairs;
      if (slot < near_pairs) {
        near_xi[slot] = c.xi;
        placed = true;
      } else if (slot < near_pairs + far_pairs) {
        // A far pair's spring is reset at its next test if it is open.
        far_xi[slot - near_pairs] = c.xi;
        if (c.xi != 0.0) far_live[slot - near_pairs] = 1;
        placed = true;
      }
    } else if (c.j < n + ni && c.i < n) {
      IntruderContacts& k = ic[c.j - n];
      const auto it =
          std::lower_bound(k.cand.begin(), k.cand.end(), static_cast<std::int32_t>(c.i));
      if (it != k.cand.end() && *it == c.i) {
        k.xi[it - k.cand.begin()] = c.xi;
        placed = true;
      }
    }
    if (!placed)
      throw std::invalid_argument("dem: state holds a tangential spring (" + std::to_string(c.i) +
                                  ", " + std::to_string(c.j) +
                                  ") between particles that are not near each other");
  }
}

// The candidate list from the grid; the springs of the contact list move
// into it (transfer_springs: a contact list's rows are sorted like any
// list's), and the contact list is drawn from it.
void Simulation::Impl::rebuild_disks() {
#pragma omp single
  grid.bin(x.data(), y.data(), n);
  build_half_list(grid, arrays(), p.neighbor_skin, cand_list, scratch);
  transfer_springs(near, near_xi, cand_list, cand_xi, n);
  transfer_springs(far, far_xi, cand_list, cand_xi, n, true);
#pragma omp single
  {
    xref_cand = x;
    yref_cand = y;
    cand_disp = 0.0;
    choose_contact_skin();
    ++rebuilds;
  }
  draw_contacts(true, 0.0);
#pragma omp single
  draws_at_build = draws;
#pragma omp single
  compute_shares(omp_get_num_threads());
}

// The contact list, near list and far block (split_half_list), from the
// candidate list. Unless the candidate list was just built (and holds the
// springs), the springs first go back to their candidate slots, all others
// zero: a pair out of the contact list is open and its spring zero. Each
// thread does the rows of split_half_list's static range, so no barrier is
// needed between the two, and the new lists are written over the old ones,
// which split_half_list writes only after its first barrier. A far pair is
// open at the draw (beyond touch_skin of touching), so its spring and
// forces start at zero, as the pair loop would make them at this step.
// dmax: the largest displacement since the last draw, added to the
// intruder lists' bound (the reference positions move to the present ones).
void Simulation::Impl::draw_contacts(bool fresh_candidates, double dmax) {
  const auto [r0, r1] = thread_rows(n);
  if (!fresh_candidates) {
    std::fill(cand_xi.begin() + cand_list.row_start[r0], cand_xi.begin() + cand_list.row_start[r1],
              0.0);
    for (std::int32_t e = near.row_start[r0]; e < near.row_start[r1]; ++e)
      cand_xi[near_from[e]] = near_xi[e];
    for (std::int32_t k = far.row_start[r0]; k < far.row_start[r1]; ++k)
      cand_xi[far_from[k]] = far_xi[k];
  }
  split_half_list(cand_list, cand_xi, arrays(), p.touch_skin, contact_skin_now, near, near_xi,
                  near_from, far, far_from, cand_slot, scratch);
#pragma omp single
  {
    near_pairs = static_cast<std::int32_t>(near.pairs());
    far_pairs = static_cast<std::int32_t>(far.pairs());
    const auto nf = static_cast<std::size_t>(far_pairs);
    far_xi.assign(nf, 0.0);
    far_live.assign(nf, 0);
    far_hit.resize(nf);
    // The pair loop writes every near pair before the gather reads it; the
    // far ones and the one after them (the gather's padding) are +0.0.
    const auto np = static_cast<std::size_t>(near_pairs);
    pfx.resize(np + nf + 1);
    pfy.resize(np + nf + 1);
    std::fill(pfx.begin() + near_pairs, pfx.end(), 0.0);
    std::fill(pfy.begin() + near_pairs, pfy.end(), 0.0);
    if (p.rotation) {
      pft.resize(np + nf + 1);
      std::fill(pft.begin() + near_pairs, pft.end(), 0.0);
    }
    if (padded_gather) gather_slots.resize(n);
    xref = x;
    yref = y;
    disp_at_intruder_build += dmax;
    ++draws;
  }
  if (padded_gather) {
    // The slots of the static range of disks. No barrier is needed after
    // them: the gather comes after the step's second barrier (and in a
    // call outside a team, after this one).
    fill_gather_slots(r0, r1);
  }
}

// The gather's slots (GatherSlots) of the present contact list for disks
// [i0, i1). Slot k of disk i is its k-th partner pair, or a pair of its own
// row after them, or the padding, chosen by integer selects: the counts
// vary from disk to disk, and branches on them would mispredict as the
// gather's loops did.
void Simulation::Impl::fill_gather_slots(std::int32_t i0, std::int32_t i1) {
  const std::int32_t* const rs = near.row_start.data();
  const std::int32_t* const is = near.in_start.data();
  static constexpr std::int32_t kNoPairs[1] = {0};
  const std::int32_t* const ip = near.in_pair.empty() ? kNoPairs : near.in_pair.data();
  const std::int32_t padding = near_pairs + far_pairs;
  const auto last_in =
      std::max<std::int32_t>(static_cast<std::int32_t>(near.in_pair.size()) - 1, 0);
  std::int32_t* const slot = gather_slots.pair.data();
  std::uint8_t* const partner = gather_slots.partner.data();
  std::uint8_t* const total = gather_slots.total.data();
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::int32_t a = is[i], c_in = is[i + 1] - a;
    const std::int32_t b = rs[i], c_all = c_in + rs[i + 1] - b;
    for (std::int32_t k = 0; k < kGatherWidth; ++k) {
      // Clamped, so that the index read is in range whichever is chosen.
      const std::int32_t in_pair = ip[std::min(a + k, last_in)];
      const std::int32_t own = b + k - c_in;
      slot[static_cast<std::size_t>(i) * kGatherWidth + k] =
          k < c_in ? in_pair : (k < c_all ? own : padding);
    }
    partner[i] = static_cast<std::uint8_t>(std::min(c_in, kGatherWidth));
    total[i] = static_cast<std::uint8_t>(std::min(c_all, 255));
  }
}

// The contact skin for the candidate list being built, from how the last
// one was used (serial). A draw costs about one step and saves a fifth of
// the pair loop's pairs, so it pays while the draws are at least
// contact_draw_min_steps apart: with contact_skin the last list's draws
// came every life / (draws + 1) steps; with the neighbour skin (one draw
// per build) they would have come every life * contact_skin / neighbor_skin
// steps (the displacement per step is the same). Which skin is used
// changes no result.
void Simulation::Impl::choose_contact_skin() {
  const std::int64_t life = step - step_at_build;
  if (rebuilds > 0 && life > 0) {
    const double interval =
        contact_skin_now < p.neighbor_skin
            ? static_cast<double>(life) / static_cast<double>(draws - draws_at_build + 1)
            : static_cast<double>(life) * p.contact_skin / p.neighbor_skin;
    contact_skin_now = interval >= static_cast<double>(p.contact_draw_min_steps) ? p.contact_skin
                                                                                 : p.neighbor_skin;
  }
  step_at_build = step;
}

// Largest displacement of a disk since the candidate build (serial). The
// maximum is taken on the bits (nonnegative_order_bits, which skips a NaN
// as std::max did), so that the x86-64-v3 build vectorises the loop: it
// runs at every draw, while the other threads wait.
double Simulation::Impl::candidate_displacement() const {
  const double* __restrict px = x.data();
  const double* __restrict py = y.data();
  const double* __restrict rx = xref_cand.data();
  const double* __restrict ry = yref_cand.data();
  const double box = lx, half_box = half_lx;
  std::int64_t maxbits = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    const double dx = minimum_image(px[i] - rx[i], box, half_box), dy = py[i] - ry[i];
    const std::int64_t b = nonnegative_order_bits(dx * dx + dy * dy);
    maxbits = b > maxbits ? b : maxbits;
  }
  return std::sqrt(std::bit_cast<double>(maxbits));
}

}  // namespace granudrag::dem
