#include "dem/neighbor.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace granudrag::dem {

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
                     std::vector<std::vector<std::int32_t>>& scratch) {
  const int nt = omp_get_num_threads();
  const int tid = omp_get_thread_num();
  const std::int32_t n = d.n;
#pragma omp single
  {
    if (static_cast<int>(scratch.size()) < nt) scratch.resize(nt);
    out.row_start.assign(static_cast<std::size_t>(n) + 1, 0);
  }
  const std::int32_t i0 = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * tid / nt);
  const std::int32_t i1 = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * (tid + 1) / nt);
  std::vector<std::int32_t>& local = scratch[tid];
  local.clear();
  const double half_lx = 0.5 * d.lx;
  const int nx = grid.nx(), ny = grid.ny();
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::size_t row_begin = local.size();
    const double xi = d.x[i], yi = d.y[i], ri = d.radius[i];
    const bool fi = d.fixed[i] != 0;
    const int cx = grid.cell_x(xi), cy = grid.cell_y(yi);
    const int dx_lo = nx >= 3 ? -1 : 0, dx_hi = nx >= 3 ? 1 : 0;
    for (int oy = -1; oy <= 1; ++oy) {
      const int yy = cy + oy;
      if (yy < 0 || yy >= ny) continue;
      for (int ox = dx_lo; ox <= dx_hi; ++ox) {
        int xx = cx + ox;
        if (xx < 0) xx += nx;
        if (xx >= nx) xx -= nx;
        for (const std::int32_t* it = grid.begin(xx, yy); it != grid.end(xx, yy); ++it) {
          const std::int32_t j = *it;
          if (j <= i) continue;
          if (fi && d.fixed[j]) continue;
          const double dx = minimum_image(xi - d.x[j], d.lx, half_lx);
          const double dy = yi - d.y[j];
          const double cut = ri + d.radius[j] + skin;
          if (dx * dx + dy * dy < cut * cut) local.push_back(j);
        }
      }
    }
    // Rows short: insertion sort into ascending j.
    for (std::size_t a = row_begin + 1; a < local.size(); ++a) {
      const std::int32_t v = local[a];
      std::size_t b = a;
      while (b > row_begin && local[b - 1] > v) {
        local[b] = local[b - 1];
        --b;
      }
      local[b] = v;
    }
    out.row_start[i + 1] = static_cast<std::int32_t>(local.size() - row_begin);
  }
#pragma omp barrier
#pragma omp single
  {
    for (std::int32_t i = 0; i < n; ++i) out.row_start[i + 1] += out.row_start[i];
    out.nbr.resize(out.row_start[n]);
  }
  std::copy(local.begin(), local.end(), out.nbr.begin() + out.row_start[i0]);
#pragma omp barrier
}

void build_transpose(HalfList& list, std::int32_t n) {
  list.in_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const std::int32_t j : list.nbr) ++list.in_start[j + 1];
  for (std::int32_t i = 0; i < n; ++i) list.in_start[i + 1] += list.in_start[i];
  list.in_pair.resize(list.nbr.size());
  list.owner.resize(list.nbr.size());
  for (std::int32_t i = 0; i < n; ++i)
    std::fill(list.owner.begin() + list.row_start[i], list.owner.begin() + list.row_start[i + 1],
              i);
  std::vector<std::int32_t> fill(list.in_start.begin(), list.in_start.end() - 1);
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t p = list.row_start[i]; p < list.row_start[i + 1]; ++p)
      list.in_pair[fill[list.nbr[p]]++] = p;
}

void transfer_springs(const HalfList& old_list, const std::vector<double>& old_xi,
                      const HalfList& new_list, std::vector<double>& new_xi, std::int32_t n) {
#pragma omp single
  new_xi.assign(new_list.nbr.size(), 0.0);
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
