// Renumberings of a packing's mobile disks, for measuring what the order of
// the per-disk arrays costs (bench_scaling's `order`): the packer's own
// (cell rows, ids ascending within a cell), a Hilbert curve over cells of
// one small-disk diameter, and a random permutation. The engine computes
// the same physics for any of them: the disks are the same, only their ids
// differ (so trajectories differ in the last bits, since sums run in id order).
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/dem.h"

namespace granudrag::bench {

// Position of cell (x, y) along the Hilbert curve that fills the square of
// side 2^bits cells: at each level, from the coarsest, the quadrant's index
// in the curve's order, then the coordinates rotated (and reflected) into
// that quadrant's frame.
inline std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits) {
  const std::uint32_t side = 1u << bits;
  std::uint64_t index = 0;
  for (std::uint32_t half = side >> 1; half > 0; half >>= 1) {
    const std::uint32_t qx = (x & half) ? 1u : 0u, qy = (y & half) ? 1u : 0u;
    index += static_cast<std::uint64_t>(half) * half * ((3u * qx) ^ qy);
    if (qy == 0) {
      if (qx == 1) {
        x = side - 1 - x;
        y = side - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return index;
}

// The state with its mobile disks renumbered by `order` ("rows" leaves it
// as the packer numbered it). A fresh packing only: no springs.
inline dem::State reorder_mobile_disks(const dem::State& st, const std::string& order,
                                       std::uint64_t seed = 1) {
  if (order == "rows") return st;
  if (!st.springs.empty())
    throw std::invalid_argument("reorder_mobile_disks: the state holds springs");
  const std::int64_t n = st.count(dem::Kind::Mobile);
  std::vector<std::int64_t> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  if (order == "random") {
    std::mt19937_64 rng(seed);
    std::shuffle(perm.begin(), perm.end(), rng);
  } else if (order == "hilbert") {
    std::vector<std::uint64_t> key(perm.size());
    for (std::int64_t i = 0; i < n; ++i) {
      const auto cx = static_cast<std::uint32_t>(st.x[i] + 0.5 * st.lx);  // cells of 1 d
      const auto cy = static_cast<std::uint32_t>(st.y[i] + 0.5 * st.ly + 1.0);
      key[i] = hilbert_index(cx, cy, 16);
    }
    std::stable_sort(perm.begin(), perm.end(),
                     [&](std::int64_t a, std::int64_t b) { return key[a] < key[b]; });
  } else {
    throw std::invalid_argument("order must be rows, hilbert or random, not " + order);
  }
  dem::State out = st;
  const bool rot = !st.omega.empty();
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t i = perm[k];
    out.x[k] = st.x[i];
    out.y[k] = st.y[i];
    out.vx[k] = st.vx[i];
    out.vy[k] = st.vy[i];
    out.fx[k] = st.fx[i];
    out.fy[k] = st.fy[i];
    out.radius[k] = st.radius[i];
    out.mass[k] = st.mass[i];
    out.species[k] = st.species[i];
    if (rot) {
      out.omega[k] = st.omega[i];
      out.torque[k] = st.torque[i];
    }
  }
  return out;
}

}  // namespace granudrag::bench
