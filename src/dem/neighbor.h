// Neighbour search for the disks: a cell grid and a half Verlet list in CSR
// form, built for the size disparity of the scene.
//
// Why this way:
// * Only disks (mobile and wall) live in the grid. Its cells are sized by the
//   largest disk-disk cutoff (2 r_large + skin = 1.7 d by default), so the
//   D = 10 d intruders never inflate them; the intruders get their own short
//   candidate lists (collect_candidates) from a query of the same grid.
// * The half list holds each pair once (row i lists j > i, ascending), so
//   every pair force is computed once. Forces are then *gathered* per disk
//   through the transpose (in_start/in_pair) in ascending partner id, never
//   scattered with atomics: the sum order is a function of the ids alone, so
//   results are bit-identical for any thread count and for any rebuild
//   schedule (pairs out of contact contribute +0.0, which changes no sum).
// * Per-pair cutoffs r_i + r_j + skin keep small-small rows short.
// * The build reads the candidates from copies of the positions in cell
//   order, so a row of three cells is one contiguous run, tests their
//   distances in chunks of pure arithmetic (vectorised) and keeps them by
//   advancing a count rather than by branches that would mispredict; each
//   thread builds the rows of its disks and the transpose is filled from
//   per-thread counts, which beats a serial transpose after a branching
//   scan (docs/log/2026-12-22-design-measurements.md).
// * Memory is O(N): grid O(N + cells), list O(pairs) = O(N).
//
// * Two levels. The list built from the grid (the candidate list, skin
//   0.3 d by default) is rebuilt rarely; the pair loop runs over a contact
//   list drawn from it by a distance test with a much smaller skin
//   (filter_half_list), redrawn whenever a disk may have moved half that
//   skin. In a dense bed many candidate pairs are open at any time and
//   the pairs near contact are markedly fewer, which the pair loop and
//   the gather feel (numbers: docs/log/2026-12-22-design-measurements.md),
//   and a redraw costs a pass over the candidates with six operands per
//   pair, a sixth of a build. Results do not change: a pair left out of the contact list
//   stays open until the next redraw and contributes +0.0.
//
// * A draw splits the contact list in the same pass (split_half_list):
//   its near list, the pairs within touch_skin (0.002 d) of touching,
//   with its transpose, and the far block, the others, open at the draw.
//   In the paper's bed a quarter of the contact list is far, and few of
//   those pairs close before the next draw (of the pairs 0.005-0.06 d
//   apart, 2 in 1660 touch 30 steps later; of those 0-0.005 d apart, 1 in
//   10), so the simulation tests them for contact each step, at a third
//   of a pair evaluation's cost, and evaluates only the ones that touch.
//
// build_half_list, filter_half_list, split_half_list and transfer_springs are collective:
// call them from every thread of an OpenMP team (or outside any parallel
// region).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "dem/lanes.h"
#include "dem/select.h"

namespace granudrag::dem {

class CellGrid {
 public:
  // Cells of at least min_cell in both directions over x in [-lx/2, lx/2)
  // (periodic) and y in [y_lo, y_hi] (positions outside are clamped into the
  // edge cells, which keeps the search correct).
  void setup(double lx, double y_lo, double y_hi, double min_cell);
  // Counting sort of the n disks into cells; stable in id. Serial, O(n).
  void bin(const double* x, const double* y, std::int32_t n);

  int cell_x(double x) const;
  int cell_y(double y) const;
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_width() const { return cw_; }
  double cell_height() const { return ch_; }
  const std::int32_t* begin(int cx, int cy) const { return order_.data() + start_[cy * nx_ + cx]; }
  const std::int32_t* end(int cx, int cy) const {
    return order_.data() + start_[cy * nx_ + cx + 1];
  }
  // Disks in cell order (cells row by row, ids ascending within a cell) and
  // the position in that order where cell (cx, cy) starts; cx may be nx for
  // the end of row cy.
  const std::int32_t* order() const { return order_.data(); }
  std::int32_t order_size() const { return static_cast<std::int32_t>(order_.size()); }
  std::int32_t cell_start(int cx, int cy) const { return start_[cy * nx_ + cx]; }

 private:
  double lx_ = 0, y_lo_ = 0, cw_ = 1, ch_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::int32_t> start_, order_, cell_of_;
};

struct HalfList {
  std::vector<std::int32_t> row_start;  // n + 1
  std::vector<std::int32_t> nbr;        // j of pair p, rows ascending
  std::vector<std::int32_t>
      owner;  // i of pair p (the row it belongs to), for flat loops over pairs
  std::vector<std::int32_t> in_start;  // n + 1
  std::vector<std::int32_t>
      in_pair;  // pairs p = (i, j) with j the row owner of in_start, ascending i
  std::size_t pairs() const { return nbr.size(); }
};

struct DiskArrays {
  const double* x;
  const double* y;
  const double* radius;
  const std::uint8_t* fixed;  // 1 for wall disks: fixed-fixed pairs are skipped
  std::int32_t n;
  double lx;
};

// Per-thread buffers of build_half_list, kept between calls so that a
// rebuild allocates nothing once the lists have reached their size.
struct ListScratch {
  struct PerThread {
    std::vector<std::int32_t> rows;     // the thread's rows, concatenated
    std::vector<std::int32_t> row_len;  // length of each of its rows
    std::vector<std::int32_t> in_next;  // per disk j: its pairs from these rows, then the
                                        // next free slot of in_pair for them
    // filter_half_list: the distance test of each source pair of these
    // rows (1 to keep), the number of kept pairs before each (of these
    // rows, then of the transpose's entries of these partners), and their
    // totals.
    std::vector<std::int32_t> near, before;
    std::int64_t kept = 0, kept_in = 0;
    // split_half_list: the same for the far block.
    std::vector<std::int32_t> far, before_far;
    std::int64_t kept_far = 0;
  };
  std::vector<PerThread> threads;
  std::vector<std::int32_t> to_out;  // filter_half_list: slot of each source pair
  HalfList no_far;                   // filter_half_list: the (empty) far block of its split
  std::vector<std::int32_t> no_far_from;
  // Positions, radii and wall flags in the grid's cell order (that of
  // CellGrid::order()), so that the candidates of a row of three cells are
  // read as one contiguous run.
  std::vector<double> x, y, radius;
  std::vector<std::uint8_t> fixed;
};

// Pairs (i < j) with |r_i - r_j| < r_i + r_j + skin, minimum image in x,
// with the owner of every pair and the transpose (in_start / in_pair), from
// a grid binned at these positions. Each thread builds the rows of its
// static range of disks and counts, per partner, the pairs it found; the
// transpose is then filled with the threads' pairs in thread order, which
// is ascending owner id, so the list is the same for any thread count.
void build_half_list(const CellGrid& grid, const DiskArrays& d, double skin, HalfList& out,
                     ListScratch& scratch);

// The pairs of `source` (a list built with a skin at least `skin`) with
// |r_i - r_j| < r_i + r_j + skin now, in the same order, with owners and
// the transpose; from_source[p] is the slot in `source` of pair p and
// out_xi[p] = source_xi[from_source[p]]. The same arrays for any number of
// threads (static ranges of rows, assembled in thread order as in
// build_half_list). out, out_xi and from_source may hold the previous
// draw: they are written only after the call's first barrier, so the team
// may read them up to the call.
void filter_half_list(const HalfList& source, const std::vector<double>& source_xi,
                      const DiskArrays& d, double skin, HalfList& out, std::vector<double>& out_xi,
                      std::vector<std::int32_t>& from_source, ListScratch& scratch);

// Both lists of the pair loop from `source` in one pass: the near list, the
// pairs with |r_i - r_j| < r_i + r_j + near_skin now (as filter_half_list
// with that skin: rows, owners, transpose, springs near_xi from source_xi
// and source slots near_from), and the far block, the other pairs within
// `skin` (far: rows, owners, nbr and source slots far_from; no transpose).
// slot_of_source[q] is the slot of source pair q: e < P_near in the near
// list, P_near + k for far pair k, or P_near + P_far when dropped.
// Collective, the same for any number of threads; the outputs are written
// only after the call's first barrier.
void split_half_list(const HalfList& source, const std::vector<double>& source_xi,
                     const DiskArrays& d, double near_skin, double skin, HalfList& near,
                     std::vector<double>& near_xi, std::vector<std::int32_t>& near_from,
                     HalfList& far, std::vector<std::int32_t>& far_from,
                     std::vector<std::int32_t>& slot_of_source, ListScratch& scratch);

// The static range of rows [first, second) of the calling thread in
// build_half_list and filter_half_list (all rows outside a team).
std::pair<std::int32_t, std::int32_t> thread_rows(std::int32_t n);

// Copies the tangential springs of pairs present in both lists (rows sorted;
// old_list needs no transpose) into new_xi, which is first zeroed unless
// `add` (a second old list with other pairs).
void transfer_springs(const HalfList& old_list, const std::vector<double>& old_xi,
                      const HalfList& new_list, std::vector<double>& new_xi, std::int32_t n,
                      bool add = false);

// Disks j with |r_j - c| < big_radius + r_j + skin around the centre c,
// ascending id. Serial.
void collect_candidates(const CellGrid& grid, const DiskArrays& d, double cx, double cy,
                        double big_radius, double max_disk_radius, double skin,
                        std::vector<std::int32_t>& out);

// Periodic minimum image of a separation in x: dx - lx, dx + lx or dx
// exactly. Both shifts are computed and one is chosen by a mask select, so
// the pair loop stays free of branches (and vectorisable).
// V is double or Lane2 (dem/lanes.h).
template <class V>
[[gnu::always_inline]] inline V minimum_image(V dx, double lx, double half_lx) {
  return select(dx > half_lx, dx - lx, select(dx < -half_lx, dx + lx, dx));
}

}  // namespace granudrag::dem
