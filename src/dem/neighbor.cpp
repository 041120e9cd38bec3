#include "dem/neighbor.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>

namespace granudrag::dem {

std::pair<std::int32_t, std::int32_t> thread_rows(std::int32_t n) {
  const int nt = omp_get_num_threads();
  const int tid = omp_get_thread_num();
  return {static_cast<std::int32_t>(static_cast<std::int64_t>(n) * tid / nt),
          static_cast<std::int32_t>(static_cast<std::int64_t>(n) * (tid + 1) / nt)};
}

namespace {
void assemble_half_list(HalfList& out, ListScratch& scratch, std::int32_t n);
}  // namespace

void CellGrid::setup(double lx, double y_lo, double y_hi, double min_cell) {
  lx_ = lx;
  y_lo_ = y_lo;
  nx_ = std::max(1, static_cast<int>(std::floor(lx / min_cell)));
  // With fewer than three columns the -1/0/+1 sweep would visit a column
  // twice; one column and the minimum image is then correct.
  if (nx_ < 3) nx_ = 1;
  cw_ = lx / nx_;
  ny_ = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / min_cell)));
  ch_ = (y_hi - y_lo) / ny_;
  start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
}

int CellGrid::cell_x(double x) const {
  const double f = std::floor((x + 0.5 * lx_) / cw_);
  if (!(f >= 0.0)) return 0;  // also NaN: the watchdog reports it
  if (f >= nx_) return nx_ - 1;
  return static_cast<int>(f);
}

int CellGrid::cell_y(double y) const {
  const double f = std::floor((y - y_lo_) / ch_);
  if (!(f >= 0.0)) return 0;  // also NaN: the watchdog reports it
  if (f >= ny_) return ny_ - 1;
  return static_cast<int>(f);
}

void CellGrid::bin(const double* x, const double* y, std::int32_t n) {
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_;
  std::fill(start_.begin(), start_.end(), 0);
  cell_of_.resize(n);
  order_.resize(n);
  for (std::int32_t i = 0; i < n; ++i) {
    const int c = cell_y(y[i]) * nx_ + cell_x(x[i]);
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::int32_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = i;
}

void build_half_list(const CellGrid& grid, const DiskArrays& d, double skin, HalfList& out,
                     ListScratch& scratch) {
  const int nt = omp_get_num_threads();
  const int tid = omp_get_thread_num();
  const std::int32_t n = d.n;
  const auto [i0, i1] = thread_rows(n);
  // Cell-ordered copies of the positions, radii and wall flags, each thread
  // a static part (the loop's barrier ends it).
  const std::int32_t m = grid.order_size();
  const std::int32_t* const sid = grid.order();  // disk ids in cell order
#pragma omp single
  {
    if (static_cast<int>(scratch.threads.size()) < nt) scratch.threads.resize(nt);
    scratch.x.resize(m);
    scratch.y.resize(m);
    scratch.radius.resize(m);
    scratch.fixed.resize(m);
  }
#pragma omp for schedule(static)
  for (std::int32_t k = 0; k < m; ++k) {
    const std::int32_t j = sid[k];
    scratch.x[k] = d.x[j];
    scratch.y[k] = d.y[j];
    scratch.radius[k] = d.radius[j];
    scratch.fixed[k] = d.fixed[j];
  }
  ListScratch::PerThread& mine = scratch.threads[tid];
  const double* const sx = scratch.x.data();
  const double* const sy = scratch.y.data();
  const double* const sr = scratch.radius.data();
  const std::uint8_t* const sf = scratch.fixed.data();
  std::vector<std::int32_t>& rows = mine.rows;
  mine.row_len.resize(static_cast<std::size_t>(i1 - i0));
  mine.in_next.assign(static_cast<std::size_t>(n), 0);
  std::size_t used = 0;
  const double half_lx = 0.5 * d.lx;
  const int nx = grid.nx(), ny = grid.ny();
  // The candidates of one row of cells: one run of the cell order, or two
  // where the three columns wrap around the periodic edge.
  const auto scan = [&](std::int32_t k0, std::int32_t k1, std::int32_t i, double xi, double yi,
                        double ri, bool fi) __attribute__((always_inline)) {
    if (rows.size() < used + static_cast<std::size_t>(k1 - k0))
      rows.resize(2 * (used + static_cast<std::size_t>(k1 - k0)) + 64);
    std::int32_t* const buf = rows.data();
    // In chunks: first the distance test of every candidate (a loop of
    // pure arithmetic, which the x86-64-v3 build vectorises), then each
    // candidate written and kept by advancing the count, since the tests
    // vary from candidate to candidate and would be mispredicted branches.
    constexpr std::int32_t kChunk = 32;
    alignas(32) std::int64_t near[kChunk];
    for (std::int32_t k = k0; k < k1; k += kChunk) {
      const std::int32_t m = std::min(kChunk, k1 - k);
      const double* const cx = sx + k;
      const double* const cy = sy + k;
      const double* const cr = sr + k;
      std::int32_t a = 0;
#if !defined(__AVX2__)
      // The portable build does not vectorise this loop itself: two
      // candidates per SSE2 instruction on Lane2 (the same arithmetic).
      for (; a + 1 < m; a += 2) {
        Lane2 px, py, pr;
        std::memcpy(&px, cx + a, sizeof px);
        std::memcpy(&py, cy + a, sizeof py);
        std::memcpy(&pr, cr + a, sizeof pr);
        const Lane2 dx = minimum_image(xi - px, d.lx, half_lx);
        const Lane2 dy = yi - py;
        const Lane2 cut = ri + pr + skin;
        const Mask2 inside = dx * dx + dy * dy < cut * cut;
        near[a] = inside[0] & 1;
        near[a + 1] = inside[1] & 1;
      }
#endif
      for (; a < m; ++a) {
        const double dx = minimum_image(xi - cx[a], d.lx, half_lx);
        const double dy = yi - cy[a];
        const double cut = ri + cr[a] + skin;
        near[a] = dx * dx + dy * dy < cut * cut ? 1 : 0;
      }
      for (std::int32_t a = 0; a < m; ++a) {
        const std::int32_t j = sid[k + a];
        buf[used] = j;
        used += static_cast<std::size_t>(near[a] & (j > i) & !(fi & (sf[k + a] != 0)));
      }
    }
  };
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::size_t row_begin = used;
    const double xi = d.x[i], yi = d.y[i], ri = d.radius[i];
    const bool fi = d.fixed[i] != 0;
    const int cx = grid.cell_x(xi), cy = grid.cell_y(yi);
    for (int yy = std::max(0, cy - 1); yy <= std::min(ny - 1, cy + 1); ++yy) {
      if (nx < 3) {
        scan(grid.cell_start(0, yy), grid.cell_start(nx, yy), i, xi, yi, ri, fi);
      } else if (cx == 0) {
        scan(grid.cell_start(0, yy), grid.cell_start(2, yy), i, xi, yi, ri, fi);
        scan(grid.cell_start(nx - 1, yy), grid.cell_start(nx, yy), i, xi, yi, ri, fi);
      } else if (cx == nx - 1) {
        scan(grid.cell_start(0, yy), grid.cell_start(1, yy), i, xi, yi, ri, fi);
        scan(grid.cell_start(nx - 2, yy), grid.cell_start(nx, yy), i, xi, yi, ri, fi);
      } else {
        scan(grid.cell_start(cx - 1, yy), grid.cell_start(cx + 2, yy), i, xi, yi, ri, fi);
      }
    }
    std::int32_t* const buf = rows.data();
    // Rows are short: insertion sort into ascending j.
    for (std::size_t a = row_begin + 1; a < used; ++a) {
      const std::int32_t v = buf[a];
      std::size_t b = a;
      while (b > row_begin && buf[b - 1] > v) {
        buf[b] = buf[b - 1];
        --b;
      }
      buf[b] = v;
    }
    mine.row_len[i - i0] = static_cast<std::int32_t>(used - row_begin);
    for (std::size_t a = row_begin; a < used; ++a) ++mine.in_next[buf[a]];
  }
  assemble_half_list(out, scratch, n);
}

// The list from each thread's rows (scratch.threads[t].rows, row_len, and
// in_next holding the counts per partner), threads in order. Collective;
// ends in a barrier.
namespace {
void assemble_half_list(HalfList& out, ListScratch& scratch, std::int32_t n) {
  const int nt = omp_get_num_threads();
  const auto [i0, i1] = thread_rows(n);
  ListScratch::PerThread& mine = scratch.threads[omp_get_thread_num()];
  const std::vector<std::int32_t>& rows = mine.rows;
  const std::size_t used = static_cast<std::size_t>(
      std::accumulate(mine.row_len.begin(), mine.row_len.begin() + (i1 - i0), std::int64_t{0}));
#pragma omp barrier
#pragma omp single
  {
    // Row starts in thread order; the transpose's starts per partner j,
    // and each thread's first slot for j after the threads before it.
    out.row_start.resize(static_cast<std::size_t>(n) + 1);
    out.row_start[0] = 0;
    std::int32_t at = 0;
    for (int t = 0; t < nt; ++t) {
      const std::int32_t t0 = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * t / nt);
      for (std::size_t k = 0; k < scratch.threads[t].row_len.size(); ++k) {
        at += scratch.threads[t].row_len[k];
        out.row_start[t0 + static_cast<std::int32_t>(k) + 1] = at;
      }
    }
    out.in_start.resize(static_cast<std::size_t>(n) + 1);
    out.in_start[0] = 0;
    std::int32_t slot = 0;
    for (std::int32_t j = 0; j < n; ++j) {
      for (int t = 0; t < nt; ++t) {
        std::int32_t& c = scratch.threads[t].in_next[j];
        const std::int32_t count = c;
        c = slot;
        slot += count;
      }
      out.in_start[j + 1] = slot;
    }
    out.nbr.resize(static_cast<std::size_t>(at));
    out.owner.resize(static_cast<std::size_t>(at));
    out.in_pair.resize(static_cast<std::size_t>(at));
  }
  const std::int32_t p0 = out.row_start[i0];
  std::copy(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(used), out.nbr.begin() + p0);
  for (std::int32_t i = i0; i < i1; ++i)
    for (std::int32_t q = out.row_start[i]; q < out.row_start[i + 1]; ++q) {
      out.owner[q] = i;
      out.in_pair[mine.in_next[rows[q - p0]]++] = q;
    }
#pragma omp barrier
}
}  // namespace

void filter_half_list(const HalfList& source, const std::vector<double>& source_xi,
                      const DiskArrays& d, double skin, HalfList& out, std::vector<double>& out_xi,
                      std::vector<std::int32_t>& from_source, ListScratch& scratch) {
  // The near list of a split with one skin (its far block is empty).
  split_half_list(source, source_xi, d, skin, skin, out, out_xi, from_source, scratch.no_far,
                  scratch.no_far_from, scratch.to_out, scratch);
}

// In three passes over each thread's static range, none serial: the
// distance test of its rows' pairs at both skins (arithmetic only,
// vectorised in the x86-64-v3 build) with running counts of each block;
// their rows, owners, springs and source slots at the offsets of the pairs
// kept by the threads before, and every source pair's slot; then the near
// list's transpose for its partners, read from the source's transpose
// (ascending owner already) by the slots. A barrier between passes; the
// arrays do not depend on the number of threads.
void split_half_list(const HalfList& source, const std::vector<double>& source_xi,
                     const DiskArrays& d, double near_skin, double skin, HalfList& near,
                     std::vector<double>& near_xi, std::vector<std::int32_t>& near_from,
                     HalfList& far, std::vector<std::int32_t>& far_from,
                     std::vector<std::int32_t>& slot_of_source, ListScratch& scratch) {
  const int nt = omp_get_num_threads();
  const int tid = omp_get_thread_num();
  const std::int32_t n = d.n;
  const auto [i0, i1] = thread_rows(n);
#pragma omp single
  {
    if (static_cast<int>(scratch.threads.size()) < nt) scratch.threads.resize(nt);
    slot_of_source.resize(source.pairs());
    near.row_start.resize(static_cast<std::size_t>(n) + 1);
    near.in_start.resize(static_cast<std::size_t>(n) + 1);
    far.row_start.resize(static_cast<std::size_t>(n) + 1);
  }
  ListScratch::PerThread& mine = scratch.threads[tid];
  const std::int32_t s0 = source.row_start[i0], s1 = source.row_start[i1];
  const std::int32_t k0 = source.in_start[i0], k1 = source.in_start[i1];
  const auto span = static_cast<std::size_t>(std::max(s1 - s0, k1 - k0)) + 1;
  if (mine.near.size() < span) mine.near.resize(span);
  if (mine.before.size() < span) mine.before.resize(span);
  if (mine.far.size() < span) mine.far.resize(span);
  if (mine.before_far.size() < span) mine.before_far.resize(span);
  {
    const std::int32_t* __restrict const own = source.owner.data();
    const std::int32_t* __restrict const nbr = source.nbr.data();
    const double* __restrict const x = d.x;
    const double* __restrict const y = d.y;
    const double* __restrict const r = d.radius;
    std::int32_t* __restrict const is_near = mine.near.data() - s0;
    std::int32_t* __restrict const is_far = mine.far.data() - s0;
    const double lx = d.lx, half_lx = 0.5 * d.lx;
    for (std::int32_t q = s0; q < s1; ++q) {
      const std::int32_t i = own[q], j = nbr[q];
      const double dx = minimum_image(x[i] - x[j], lx, half_lx);
      const double dy = y[i] - y[j];
      const double d2 = dx * dx + dy * dy;
      const double rc = r[i] + r[j];
      const double cut = rc + skin, cut_near = rc + near_skin;
      const std::int32_t kept = d2 < cut * cut ? 1 : 0;
      const std::int32_t close = d2 < cut_near * cut_near ? kept : 0;
      is_near[q] = close;
      is_far[q] = kept - close;
    }
    std::int32_t* __restrict const before = mine.before.data() - s0;
    std::int32_t* __restrict const before_far = mine.before_far.data() - s0;
    std::int32_t kept = 0, kept_far = 0;
    for (std::int32_t q = s0; q < s1; ++q) {
      before[q] = kept;
      before_far[q] = kept_far;
      kept += is_near[q];
      kept_far += is_far[q];
    }
    before[s1] = kept;
    before_far[s1] = kept_far;
    mine.kept = kept;
    mine.kept_far = kept_far;
  }
#pragma omp barrier
  std::int64_t offset = 0, far_offset = 0, total = 0, far_total = 0;
  for (int t = 0; t < nt; ++t) {
    if (t < tid) {
      offset += scratch.threads[t].kept;
      far_offset += scratch.threads[t].kept_far;
    }
    total += scratch.threads[t].kept;
    far_total += scratch.threads[t].kept_far;
  }
#pragma omp single
  {
    const auto np = static_cast<std::size_t>(total), nf = static_cast<std::size_t>(far_total);
    near.nbr.resize(np);
    near.owner.resize(np);
    near.in_pair.resize(np);
    near_from.resize(np);
    near_xi.resize(np);
    near.row_start[n] = static_cast<std::int32_t>(total);
    far.nbr.resize(nf);
    far.owner.resize(nf);
    far_from.resize(nf);
    far.row_start[n] = static_cast<std::int32_t>(far_total);
  }
  {
    const std::int32_t* const is_near = mine.near.data() - s0;
    const std::int32_t* const is_far = mine.far.data() - s0;
    const std::int32_t* const before = mine.before.data() - s0;
    const std::int32_t* const before_far = mine.before_far.data() - s0;
    for (std::int32_t i = i0; i < i1; ++i) {
      near.row_start[i] = static_cast<std::int32_t>(offset + before[source.row_start[i]]);
      far.row_start[i] = static_cast<std::int32_t>(far_offset + before_far[source.row_start[i]]);
    }
    // Every pair up to the range's last kept one is written at the next
    // free slot of its block, which only a kept pair claims (a dropped
    // pair's values are overwritten by the next kept one): no branch that
    // the mix of kept and dropped pairs would make mispredict. Past the last
    // kept pair the slot belongs to the next thread.
    std::int32_t last = s1;
    while (last > s0 && !is_near[last - 1]) --last;
    auto e = static_cast<std::int32_t>(offset);
    for (std::int32_t q = s0; q < last; ++q) {
      near.nbr[e] = source.nbr[q];
      near.owner[e] = source.owner[q];
      near_from[e] = q;
      near_xi[e] = source_xi[q];
      e += is_near[q];
    }
    last = s1;
    while (last > s0 && !is_far[last - 1]) --last;
    auto k = static_cast<std::int32_t>(far_offset);
    for (std::int32_t q = s0; q < last; ++q) {
      far.nbr[k] = source.nbr[q];
      far.owner[k] = source.owner[q];
      far_from[k] = q;
      k += is_far[q];
    }
    // Slots: near e, far total + k, dropped the slot after both blocks.
    const auto far_base = static_cast<std::int32_t>(total);
    const auto none = static_cast<std::int32_t>(total + far_total);
    std::int32_t* const slot = slot_of_source.data();
    for (std::int32_t q = s0; q < s1; ++q) {
      const std::int32_t at_near = static_cast<std::int32_t>(offset) + before[q];
      const std::int32_t at_far = far_base + static_cast<std::int32_t>(far_offset) + before_far[q];
      slot[q] = is_near[q] ? at_near : (is_far[q] ? at_far : none);
    }
  }
#pragma omp barrier
  // The near list's transpose, for partners j of the same static range.
  const auto near_total = static_cast<std::int32_t>(total);
  {
    const std::int32_t* const slot = slot_of_source.data();
    std::int32_t* const before = mine.before.data() - k0;
    std::int32_t kept_in = 0;
    for (std::int32_t a = k0; a < k1; ++a) {
      before[a] = kept_in;
      kept_in += slot[source.in_pair[a]] < near_total ? 1 : 0;
    }
    before[k1] = kept_in;
    mine.kept_in = kept_in;
  }
#pragma omp barrier
  {
    std::int64_t in_offset = 0;
    for (int t = 0; t < tid; ++t) in_offset += scratch.threads[t].kept_in;
    const std::int32_t* const slot = slot_of_source.data();
    const std::int32_t* const before = mine.before.data() - k0;
    for (std::int32_t j = i0; j < i1; ++j)
      near.in_start[j] = static_cast<std::int32_t>(in_offset + before[source.in_start[j]]);
    if (i1 == n) near.in_start[n] = near_total;
    std::int32_t last = k1;
    while (last > k0 && slot[source.in_pair[last - 1]] >= near_total) --last;
    auto at = static_cast<std::int32_t>(in_offset);
    for (std::int32_t a = k0; a < last; ++a) {
      const std::int32_t e = slot[source.in_pair[a]];
      near.in_pair[at] = e;
      at += e < near_total ? 1 : 0;
    }
  }
#pragma omp barrier
}

void transfer_springs(const HalfList& old_list, const std::vector<double>& old_xi,
                      const HalfList& new_list, std::vector<double>& new_xi, std::int32_t n,
                      bool add) {
#pragma omp single
  if (!add) new_xi.assign(new_list.nbr.size(), 0.0);
  if (old_list.row_start.size() != static_cast<std::size_t>(n) + 1)
    return;  // no previous list (barrier above)
#pragma omp for schedule(static)
  for (std::int32_t i = 0; i < n; ++i) {
    std::int32_t a = old_list.row_start[i];
    const std::int32_t a_end = old_list.row_start[i + 1];
    std::int32_t b = new_list.row_start[i];
    const std::int32_t b_end = new_list.row_start[i + 1];
    while (a < a_end && b < b_end) {
      const std::int32_t ja = old_list.nbr[a], jb = new_list.nbr[b];
      if (ja == jb) {
        new_xi[b] = old_xi[a];
        ++a;
        ++b;
      } else if (ja < jb) {
        ++a;  // pair left the list: it was out of contact (its xi was zero)
      } else {
        ++b;
      }
    }
  }
}

void collect_candidates(const CellGrid& grid, const DiskArrays& d, double cx, double cy,
                        double big_radius, double max_disk_radius, double skin,
                        std::vector<std::int32_t>& out) {
  out.clear();
  const double reach = big_radius + max_disk_radius + skin;
  const double half_lx = 0.5 * d.lx;
  const int nx = grid.nx(), ny = grid.ny();
  int span_x = static_cast<int>(std::ceil(reach / grid.cell_width()));
  const bool all_columns = 2 * span_x + 1 >= nx;
  const int c0x = grid.cell_x(cx);
  const int y_lo = std::max(0, grid.cell_y(cy - reach)),
            y_hi = std::min(ny - 1, grid.cell_y(cy + reach));
  const int x_lo = all_columns ? 0 : -span_x, x_hi = all_columns ? nx - 1 : span_x;
  for (int yy = y_lo; yy <= y_hi; ++yy) {
    for (int ox = x_lo; ox <= x_hi; ++ox) {
      int xx = all_columns ? ox : c0x + ox;
      if (xx < 0) xx += nx;
      if (xx >= nx) xx -= nx;
      for (const std::int32_t* it = grid.begin(xx, yy); it != grid.end(xx, yy); ++it) {
        const std::int32_t j = *it;
        const double dx = minimum_image(cx - d.x[j], d.lx, half_lx);
        const double dy = cy - d.y[j];
        const double cut = big_radius + d.radius[j] + skin;
        if (dx * dx + dy * dy < cut * cut) out.push_back(j);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace granudrag::dem
