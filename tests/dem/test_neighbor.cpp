// The half Verlet list (dem/neighbor.h) against a brute-force search: the
// same pairs, rows ascending, owners and the transpose consistent, and the
// same arrays whatever the number of threads that build it. Checked on
// disks in random id order (rows of very different lengths), with wall
// disks, across the periodic edge, and in a box too narrow for three
// columns of cells.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/neighbor.h"
#include "dem/rng.h"

namespace granudrag::dem {
namespace {

struct Disks {
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> fixed;
  double lx = 0, ly = 0;
  DiskArrays arrays() const {
    return DiskArrays{
        x.data(), y.data(), r.data(), fixed.data(), static_cast<std::int32_t>(x.size()), lx};
  }
};

// n disks of radius 0.5 or 0.7 at random places in [-lx/2, lx/2) x
// [-ly/2, ly/2] (overlaps allowed: the list does not care), one in eight
// fixed; a few placed on the periodic edge.
Disks random_disks(std::int32_t n, double lx, double ly, std::uint64_t seed) {
  Disks d;
  d.lx = lx;
  d.ly = ly;
  const CounterRng rng(RngStream::Placement, seed, 0);
  for (std::int32_t i = 0; i < n; ++i) {
    double x = (rng.uniform(4 * i) - 0.5) * lx;
    if (i % 17 == 0) x = -0.5 * lx;         // on the edge
    if (i % 19 == 0) x = 0.5 * lx - 1e-12;  // just inside the other edge
    d.x.push_back(x);
    d.y.push_back((rng.uniform(4 * i + 1) - 0.5) * ly);
    d.r.push_back(rng.uniform(4 * i + 2) < 0.5 ? 0.5 : 0.7);
    d.fixed.push_back(rng.uniform(4 * i + 3) < 0.125 ? 1 : 0);
  }
  return d;
}

HalfList build(const Disks& d, double skin, int threads) {
  CellGrid grid;
  grid.setup(d.lx, -0.5 * d.ly - 0.7, 0.5 * d.ly + 0.7, 2 * 0.7 + skin);
  grid.bin(d.x.data(), d.y.data(), static_cast<std::int32_t>(d.x.size()));
  HalfList list;
  ListScratch scratch;
#pragma omp parallel num_threads(threads)
  build_half_list(grid, d.arrays(), skin, list, scratch);
  return list;
}

// Every pair i < j within r_i + r_j + skin (minimum image in x), not both
// fixed, in (i, j) order.
std::vector<std::pair<std::int32_t, std::int32_t>> brute_force(const Disks& d, double skin) {
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  const auto n = static_cast<std::int32_t>(d.x.size());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j) {
      if (d.fixed[i] && d.fixed[j]) continue;
      double dx = d.x[i] - d.x[j];
      dx -= d.lx * std::round(dx / d.lx);
      const double dy = d.y[i] - d.y[j];
      const double cut = d.r[i] + d.r[j] + skin;
      if (dx * dx + dy * dy < cut * cut) pairs.emplace_back(i, j);
    }
  return pairs;
}

void expect_valid(const HalfList& list, const Disks& d, double skin) {
  const auto n = static_cast<std::int32_t>(d.x.size());
  std::vector<std::pair<std::int32_t, std::int32_t>> listed;
  ASSERT_EQ(list.row_start.size(), static_cast<std::size_t>(n) + 1);
  ASSERT_EQ(list.row_start[0], 0);
  ASSERT_EQ(static_cast<std::size_t>(list.row_start[n]), list.pairs());
  ASSERT_EQ(list.owner.size(), list.pairs());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t p = list.row_start[i]; p < list.row_start[i + 1]; ++p) {
      EXPECT_EQ(list.owner[p], i);
      if (p > list.row_start[i]) {
        EXPECT_LT(list.nbr[p - 1], list.nbr[p]) << "row " << i;
      }
      listed.emplace_back(i, list.nbr[p]);
    }
  EXPECT_EQ(listed, brute_force(d, skin));
  // Transpose: for each j the pairs (i, j), ascending i.
  ASSERT_EQ(list.in_start.size(), static_cast<std::size_t>(n) + 1);
  ASSERT_EQ(list.in_pair.size(), list.pairs());
  std::vector<int> seen(list.pairs(), 0);
  for (std::int32_t j = 0; j < n; ++j)
    for (std::int32_t q = list.in_start[j]; q < list.in_start[j + 1]; ++q) {
      const std::int32_t p = list.in_pair[q];
      ASSERT_GE(p, 0);
      ASSERT_LT(static_cast<std::size_t>(p), list.pairs());
      EXPECT_EQ(list.nbr[p], j);
      ++seen[p];
      if (q > list.in_start[j]) {
        EXPECT_LT(list.owner[list.in_pair[q - 1]], list.owner[p]);
      }
    }
  for (std::size_t p = 0; p < seen.size(); ++p) EXPECT_EQ(seen[p], 1) << "pair " << p;
}

void expect_same(const HalfList& a, const HalfList& b) {
  EXPECT_EQ(a.row_start, b.row_start);
  EXPECT_EQ(a.nbr, b.nbr);
  EXPECT_EQ(a.owner, b.owner);
  EXPECT_EQ(a.in_start, b.in_start);
  EXPECT_EQ(a.in_pair, b.in_pair);
}

TEST(NeighborList, MatchesBruteForceForAnyThreadCount) {
  const Disks d = random_disks(900, 24.0, 30.0, 7);
  const double skin = 0.3;
  const HalfList one = build(d, skin, 1);
  expect_valid(one, d, skin);
  EXPECT_GT(one.pairs(), 900u);  // the scene is dense enough to test something
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    expect_same(build(d, skin, threads), one);
  }
}

TEST(NeighborList, NarrowBoxUsesOneColumnAndTheMinimumImage) {
  // lx = 4 d holds two cells of 1.7 d: the grid falls back to one column.
  const Disks d = random_disks(60, 4.0, 40.0, 11);
  const double skin = 0.3;
  const HalfList one = build(d, skin, 1);
  expect_valid(one, d, skin);
  expect_same(build(d, skin, 2), one);
}

TEST(NeighborList, RebuildIntoUsedBuffersGivesTheSameList) {
  // A second build into the same list and scratch (as every rebuild does)
  // must not keep anything of the first.
  const Disks big = random_disks(900, 24.0, 30.0, 7);
  const Disks small = random_disks(300, 24.0, 30.0, 8);
  CellGrid grid;
  grid.setup(24.0, -15.7, 15.7, 1.7);
  HalfList list;
  ListScratch scratch;
  for (const Disks* d : {&big, &small}) {
    grid.bin(d->x.data(), d->y.data(), static_cast<std::int32_t>(d->x.size()));
#pragma omp parallel num_threads(2)
    build_half_list(grid, d->arrays(), 0.3, list, scratch);
  }
  expect_valid(list, small, 0.3);
}

// The contact list drawn from a candidate list: the brute-force pairs at
// the smaller skin, owners and transpose valid, each pair's source slot and
// spring carried, the same arrays for any thread count, and a second draw
// into used buffers keeps nothing of the first.
TEST(ContactList, DrawnFromTheCandidatesMatchesBruteForceForAnyThreadCount) {
  const Disks d = random_disks(900, 24.0, 30.0, 7);
  const HalfList candidates = build(d, 0.3, 1);
  std::vector<double> cand_xi(candidates.pairs());
  for (std::size_t q = 0; q < cand_xi.size(); ++q) cand_xi[q] = 1.0 + static_cast<double>(q);
  const double skin = 0.06;
  auto draw = [&](const Disks& disks, const HalfList& source, int threads, HalfList& out,
                  std::vector<double>& out_xi, std::vector<std::int32_t>& from,
                  ListScratch& scratch) {
#pragma omp parallel num_threads(threads)
    filter_half_list(source, cand_xi, disks.arrays(), skin, out, out_xi, from, scratch);
  };
  HalfList one;
  std::vector<double> one_xi;
  std::vector<std::int32_t> one_from;
  ListScratch scratch;
  draw(d, candidates, 1, one, one_xi, one_from, scratch);
  expect_valid(one, d, skin);
  EXPECT_LT(one.pairs(), candidates.pairs());
  EXPECT_GT(one.pairs(), 600u);
  ASSERT_EQ(one_from.size(), one.pairs());
  ASSERT_EQ(one_xi.size(), one.pairs());
  for (std::size_t p = 0; p < one.pairs(); ++p) {
    const std::int32_t q = one_from[p];
    ASSERT_GE(q, 0);
    ASSERT_LT(static_cast<std::size_t>(q), candidates.pairs());
    EXPECT_EQ(candidates.owner[q], one.owner[p]);
    EXPECT_EQ(candidates.nbr[q], one.nbr[p]);
    EXPECT_EQ(one_xi[p], cand_xi[q]);
  }
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    HalfList other;
    std::vector<double> other_xi;
    std::vector<std::int32_t> other_from;
    ListScratch other_scratch;
    draw(d, candidates, threads, other, other_xi, other_from, other_scratch);
    expect_same(other, one);
    EXPECT_EQ(other_from, one_from);
    EXPECT_EQ(other_xi, one_xi);
  }
  // Into the used buffers: a smaller scene.
  const Disks small = random_disks(300, 24.0, 30.0, 8);
  const HalfList small_candidates = build(small, 0.3, 2);
  cand_xi.assign(small_candidates.pairs(), 0.5);
  draw(small, small_candidates, 2, one, one_xi, one_from, scratch);
  expect_valid(one, small, skin);
}

// The near list and far block drawn in one pass from the candidates: the
// near list is the contact list at the near skin (filter_half_list's, with
// its transpose, springs and source slots), the far block the other pairs
// within the contact skin in candidate order (owners, rows), each candidate
// slot points at its pair (or past both blocks), and all of it is the same
// for any thread count and into used buffers.
TEST(ContactList, SplitIntoNearListAndFarBlockMatchesTwoDraws) {
  const Disks d = random_disks(900, 24.0, 30.0, 7);
  const HalfList candidates = build(d, 0.3, 1);
  std::vector<double> cand_xi(candidates.pairs());
  for (std::size_t q = 0; q < cand_xi.size(); ++q) cand_xi[q] = 1.0 + static_cast<double>(q);
  const double near_skin = 0.04, skin = 0.2;
  struct Split {
    HalfList near, far;
    std::vector<double> near_xi;
    std::vector<std::int32_t> near_from, far_from, slot;
    ListScratch scratch;
  };
  auto split = [&](const Disks& disks, const HalfList& source, int threads, Split& s) {
#pragma omp parallel num_threads(threads)
    split_half_list(source, cand_xi, disks.arrays(), near_skin, skin, s.near, s.near_xi,
                    s.near_from, s.far, s.far_from, s.slot, s.scratch);
  };
  // The reference: two draws.
  HalfList near_ref, contact_ref;
  std::vector<double> near_ref_xi, contact_ref_xi;
  std::vector<std::int32_t> near_ref_from, contact_ref_from;
  ListScratch scratch;
  filter_half_list(candidates, cand_xi, d.arrays(), near_skin, near_ref, near_ref_xi, near_ref_from,
                   scratch);
  filter_half_list(candidates, cand_xi, d.arrays(), skin, contact_ref, contact_ref_xi,
                   contact_ref_from, scratch);
  std::vector<char> is_near(candidates.pairs(), 0);
  for (const std::int32_t q : near_ref_from) is_near[q] = 1;
  std::vector<std::int32_t> far_ref_from;
  for (const std::int32_t q : contact_ref_from)
    if (!is_near[q]) far_ref_from.push_back(q);
  ASSERT_GT(near_ref.pairs(), 300u);
  ASSERT_GT(far_ref_from.size(), 300u);

  Split one;
  split(d, candidates, 1, one);
  expect_same(one.near, near_ref);
  EXPECT_EQ(one.near_xi, near_ref_xi);
  EXPECT_EQ(one.near_from, near_ref_from);
  EXPECT_EQ(one.far_from, far_ref_from);
  const auto n = static_cast<std::int32_t>(d.x.size());
  ASSERT_EQ(one.far.row_start.size(), static_cast<std::size_t>(n) + 1);
  ASSERT_EQ(one.far.pairs(), far_ref_from.size());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t k = one.far.row_start[i]; k < one.far.row_start[i + 1]; ++k) {
      EXPECT_EQ(one.far.owner[k], i);
      EXPECT_EQ(candidates.owner[one.far_from[k]], i);
      EXPECT_EQ(candidates.nbr[one.far_from[k]], one.far.nbr[k]);
    }
  const auto np = static_cast<std::int32_t>(one.near.pairs()),
             nf = static_cast<std::int32_t>(one.far.pairs());
  std::vector<std::int32_t> slot_ref(candidates.pairs(), np + nf);
  for (std::int32_t e = 0; e < np; ++e) slot_ref[one.near_from[e]] = e;
  for (std::int32_t k = 0; k < nf; ++k) slot_ref[one.far_from[k]] = np + k;
  EXPECT_EQ(one.slot, slot_ref);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    Split other;
    split(d, candidates, threads, other);
    expect_same(other.near, one.near);
    EXPECT_EQ(other.far.row_start, one.far.row_start);
    EXPECT_EQ(other.far.owner, one.far.owner);
    EXPECT_EQ(other.far.nbr, one.far.nbr);
    EXPECT_EQ(other.near_xi, one.near_xi);
    EXPECT_EQ(other.near_from, one.near_from);
    EXPECT_EQ(other.far_from, one.far_from);
    EXPECT_EQ(other.slot, one.slot);
  }
  // Into the used buffers: a smaller scene.
  const Disks small = random_disks(300, 24.0, 30.0, 8);
  const HalfList small_candidates = build(small, 0.3, 2);
  cand_xi.assign(small_candidates.pairs(), 0.5);
  split(small, small_candidates, 2, one);
  expect_valid(one.near, small, near_skin);
  EXPECT_EQ(one.near.pairs() + one.far.pairs(), brute_force(small, skin).size());
}

}  // namespace
}  // namespace granudrag::dem
