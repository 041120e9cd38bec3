// The two forms of the per-disk gather of pair forces (simulation.cpp:
// gather_loops over the list, gather_padded over fixed slots per disk) give
// the same bits: a crowded scene where disks touch more others than the
// padded gather has slots, run with either form on 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "dem/dem.h"
#include "dem_test_util.h"

namespace granudrag::dem {
namespace {

// Two clusters, compressed so that every listed pair touches:
// * small disk 3 inside a ring of seven small disks (ids 0-2 and 4-7): its
//   three partner pairs (owners 0, 1, 2) and four pairs of its own row make
//   seven, one beyond the six slots, from its own row;
// * a large disk (id 16) inside a ring of eight small disks (ids 8-15):
//   eight partner pairs, two beyond the slots.
// Each ring disk also touches its two ring neighbours. Initial velocities
// make the clusters breathe and spin (rotation on).
State crowded_state(const Scene& scene) {
  std::vector<DiskPlacement> disks;
  const double small_ring = 0.97;  // 0.03 d overlap with the small centre
  for (int k = 0; k < 8; ++k) {
    if (k == 3) {
      disks.push_back({-8.0, 0.0, false});
      continue;
    }
    const double a = 2.0 * test::pi() * (k < 3 ? k : k - 1) / 7.0;
    disks.push_back({-8.0 + small_ring * std::cos(a), small_ring * std::sin(a), false});
  }
  const double large_ring = 0.5 * (scene.small_diameter + scene.large_diameter) - 0.03;
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * test::pi() * k / 8.0;
    disks.push_back({8.0 + large_ring * std::cos(a), large_ring * std::sin(a), false});
  }
  disks.push_back({8.0, 0.0, true});
  State st = make_state(scene, disks);
  for (std::size_t i = 0; i < st.x.size(); ++i) {
    st.vx[i] = 1e-3 * std::sin(1.7 * static_cast<double>(i));
    st.vy[i] = 1e-3 * std::cos(2.3 * static_cast<double>(i));
  }
  return st;
}

State run_crowded(int padded_gather_min_disks, int threads) {
  const Scene scene = test::open_scene(30.0, 30.0, 16, 1);
  DynamicsParams p = test::frictionless_bottom();
  p.rotation = true;
  p.threads = threads;
  p.padded_gather_min_disks = padded_gather_min_disks;
  Simulation sim(scene, p, crowded_state(scene));
  sim.run(400);
  return sim.state();
}

TEST(Gather, PaddedSlotsGiveTheBitsOfTheListLoops) {
  const State loops = run_crowded(1 << 20, 1);  // the list loops
  // The clusters did evolve (the pairs pushed the disks apart).
  const State start = crowded_state(test::open_scene(30.0, 30.0, 16, 1));
  EXPECT_GT(std::fabs(loops.x[3] - start.x[3]) + std::fabs(loops.x[0] - start.x[0]), 1e-4);
  for (const int threads : {1, 2}) {
    const State padded = run_crowded(0, threads);
    EXPECT_EQ(hash_state(padded), hash_state(loops)) << threads << " threads";
    for (std::size_t i = 0; i < loops.x.size(); ++i) {
      EXPECT_EQ(std::memcmp(&padded.vx[i], &loops.vx[i], sizeof(double)), 0) << "disk " << i;
      EXPECT_EQ(std::memcmp(&padded.omega[i], &loops.omega[i], sizeof(double)), 0) << "disk " << i;
    }
  }
}

TEST(Gather, NegativeThresholdIsRejected) {
  const Scene scene = test::open_scene(30.0, 30.0, 16, 1);
  DynamicsParams p = test::frictionless_bottom();
  p.padded_gather_min_disks = -1;
  EXPECT_THROW(Simulation(scene, p, crowded_state(scene)), std::invalid_argument);
}

TEST(Gather, NegativeOrNonFiniteTouchSkinIsRejected) {
  const Scene scene = test::open_scene(30.0, 30.0, 16, 1);
  for (const double bad : {-0.01, std::nan(""), HUGE_VAL}) {
    DynamicsParams p = test::frictionless_bottom();
    p.touch_skin = bad;
    EXPECT_THROW(Simulation(scene, p, crowded_state(scene)), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace granudrag::dem
