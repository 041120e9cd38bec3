// The paper scene (App. A: N = 4000 with 124 wall disks, two intruders of
// D = 10 d at Delta = 20 d, phi = 0.80): packing, equilibration,
// thread-count independence (golden hash) and resume.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "dem_test_util.h"

namespace granudrag::dem {
namespace {

const PackResult& paper_packing() {
  static const PackResult r = [] {
    const auto t0 = std::chrono::steady_clock::now();
    PackParams pp;
    pp.target_phi = 0.80;
    PackResult res = pack(paper_scene(), pp, 2024);
    std::printf("packed in %lld FIRE iterations, %.2f s\n", static_cast<long long>(res.iterations),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return res;
  }();
  return r;
}

TEST(PaperScene, PacksToPhi080WithSmallOverlaps) {
  const Scene scene = paper_scene();
  EXPECT_EQ(scene.lx, 62.0);
  EXPECT_NEAR(scene.ly, 94.98, 0.01);
  const PackResult& r = paper_packing();
  EXPECT_NEAR(r.phi, 0.80, 1e-9);
  EXPECT_LE(r.max_overlap, 1e-3);
  const State& s = r.state;
  ASSERT_EQ(s.size(), 4002u);
  EXPECT_EQ(s.count(Kind::Mobile), 3876);
  EXPECT_EQ(s.count(Kind::Wall), 124);
  EXPECT_EQ(s.count(Kind::Intruder), 2);
  // Independent brute-force check of every overlap.
  double worst = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.kind[i] != 0 && s.kind[j] != 0) continue;
      worst = std::max(worst, s.radius[i] + s.radius[j] - test::distance(s, i, j));
    }
  std::printf("largest overlap %.3e d\n", worst);
  for (std::size_t i = 0; i < 3876; ++i) {
    EXPECT_LT(std::fabs(s.y[i]), 0.5 * scene.ly);
    EXPECT_GE(std::hypot(s.x[i] - s.x[4000], s.y[i] - s.y[4000]), 5.0 + s.radius[i] - 1e-3);
    EXPECT_GE(std::hypot(s.x[i] - s.x[4001], s.y[i] - s.y[4001]), 5.0 + s.radius[i] - 1e-3);
  }
  EXPECT_LE(worst, 1e-3);
  EXPECT_GT(worst, 0.0);  // touching, not a dilute gas
}

// A 64000-disk box (App. A: Lx = 248 d, Ly = 373.83 d): with seed 2024 the
// unconfined minimisation pushes one disk through the upper wall; the
// packer must notice and repeat it confined, so that no mobile disk ends
// beyond a wall line and the run can start (bench_scaling met this).
TEST(PaperScene, LargeBoxPackingKeepsEveryDiskInside) {
  Scene scene = paper_scene();
  scene.lx = 248.0;
  scene.ly = 373.83179097994741;
  scene.n_small = scene.n_large = 31752;
  PackParams pp;
  pp.target_phi = 0.80;
  pp.phi_tolerance = 2e-3;
  const PackResult r = pack(scene, pp, 2024);
  const State& s = r.state;
  std::int64_t outside = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == 0 && std::fabs(s.y[i]) > 0.5 * scene.ly) ++outside;
  EXPECT_EQ(outside, 0);
  EXPECT_LE(r.max_overlap, 1e-3);
  DynamicsParams p;
  p.drag_force = 2.5e-2;
  Simulation sim(scene, p, s);
  EXPECT_NO_THROW(sim.run(10));
}

TEST(PaperScene, UnreachablePackingFractionFailsClearly) {
  // 1:1 bidisperse disks at phi = 0.88 in a small walled box: above jamming.
  Scene scene = test::open_scene(20.0, 1.0, 150, 150);
  scene.walls = true;
  const double area = 3.14159265358979 / 4.0 * 150 * (1.0 + 1.96) + 3.14159265358979 / 8.0 * 40;
  scene.ly = area / (0.88 * 20.0);
  PackParams pp;
  pp.max_iterations = 100000;
  try {
    pack(scene, pp, 1);
    FAIL() << "packing above jamming succeeded";
  } catch (const PackingError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("phi = 0.88"), std::string::npos);
  }
  scene.ly = area / (0.95 * 20.0);
  EXPECT_THROW(pack(scene, pp, 1), PackingError);  // above close packing: refused at once
}

TEST(PaperScene, EquilibrationEndsWithIntrudersAtRest) {
  const Scene scene = paper_scene();
  EquilibrateParams eq;
  eq.ke_threshold = 1e-10;
  eq.max_time = 3000.0;
  DynamicsParams p;
  p.threads = 2;
  const EquilibrateResult r = equilibrate(scene, p, paper_packing().state, eq);
  std::printf("equilibrated to KE/body %.3e in %.0f t0 (%zu samples), removed |V| = %.3e\n",
              r.ke_per_body.back(), r.time.back(), r.time.size(), r.intruder_speed_removed);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.ke_per_body.back(), 1e-10);
  EXPECT_GT(r.ke_per_body[1], r.ke_per_body.back());
  EXPECT_LT(r.intruder_speed_removed, 1e-5);
  const State& s = r.state;
  EXPECT_EQ(s.vx[4000], 0.0);
  EXPECT_EQ(s.vx[4001], 0.0);
  // Under F_drag = 0 the intruders stay put.
  Simulation sim(scene, p, s);
  sim.run(2000);
  EXPECT_LT(std::fabs(sim.intruder_x(0)), 1e-4);
  EXPECT_EQ(sim.intruder_x(0) - sim.intruder_x(1), 0.0);  // rigid pair
}

std::uint64_t drag_hash(int threads, std::int64_t steps) {
  DynamicsParams p;
  p.drag_force = 2.5e-2;
  p.threads = threads;
  Simulation sim(paper_scene(), p, paper_packing().state);
  sim.run(steps);
  return hash_state(sim.state());
}

// Hash of the state after 3000 drag steps from the seed-2024 packing. A change
// of this constant means the physics or the arithmetic changed; the test
// prints the new value to update it deliberately.
constexpr std::uint64_t kGoldenHash = 0x657a413b4a4b752aULL;

TEST(PaperScene, GoldenHashIsIndependentOfThreadsAndRuns) {
  const std::uint64_t one = drag_hash(1, 3000);
  const std::uint64_t two = drag_hash(2, 3000);
  const std::uint64_t again = drag_hash(1, 3000);
  std::printf("state hash after 3000 steps: 0x%016llx\n", static_cast<unsigned long long>(one));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, again);
  EXPECT_EQ(one, kGoldenHash);
}

// The paper configuration: rotating disks, bottom friction, and a force well
// above yield, so the bed flows, contacts slide and open, and the neighbour
// lists are rebuilt during the run. Same rule as kGoldenHash.
constexpr std::uint64_t kGoldenHashFlowing = 0x25056798d2743664ULL;

constexpr std::uint64_t kGoldenHashFlowingSignLaw = 0xe0910985a809df95ULL;

struct FlowingRun {
  std::uint64_t hash = 0;
  std::int64_t far_pair_contacts = 0;
};

FlowingRun flowing_run(int threads, std::int64_t steps, BottomFriction law, bool rotation,
                       int padded_gather_min_disks, double touch_skin) {
  DynamicsParams p;
  p.padded_gather_min_disks = padded_gather_min_disks;
  p.touch_skin = touch_skin;
  p.drag_force = 6e-2;
  p.rotation = rotation;
  p.bottom_friction = law;
  p.threads = threads;
  Simulation sim(paper_scene(), p, paper_packing().state);
  sim.run(steps);
  EXPECT_GT(sim.intruder_x(0), 0.5);  // it moved
  return {hash_state(sim.state()), sim.far_pair_contacts()};
}

std::uint64_t flowing_hash(int threads, std::int64_t steps,
                           BottomFriction law = BottomFriction::Implicit, bool rotation = true,
                           int padded_gather_min_disks = DynamicsParams{}.padded_gather_min_disks) {
  return flowing_run(threads, steps, law, rotation, padded_gather_min_disks,
                     DynamicsParams{}.touch_skin)
      .hash;
}

TEST(PaperScene, GoldenHashOfFlowingRotatingBedIsIndependentOfThreads) {
  const std::uint64_t one = flowing_hash(1, 3000);
  const std::uint64_t two = flowing_hash(2, 3000);
  std::printf("flowing state hash after 3000 steps: 0x%016llx\n",
              static_cast<unsigned long long>(one));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, kGoldenHashFlowing);
}

// The explicit sign law of bottom friction (the LAMMPS comparison uses it),
// disks without rotation: the other kick and pair-loop variants.
TEST(PaperScene, GoldenHashOfFlowingBedWithSignLawIsIndependentOfThreads) {
  const std::uint64_t one = flowing_hash(1, 3000, BottomFriction::NaiveSign, false);
  const std::uint64_t two = flowing_hash(2, 3000, BottomFriction::NaiveSign, false);
  std::printf("sign-law state hash after 3000 steps: 0x%016llx\n",
              static_cast<unsigned long long>(one));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, kGoldenHashFlowingSignLaw);
}

// The gather over fixed slots per disk, which the engine takes for large
// systems only, on the paper scene: the same golden hashes.
TEST(PaperScene, GoldenHashesHoldWithThePaddedGather) {
  EXPECT_EQ(flowing_hash(2, 3000, BottomFriction::Implicit, true, 0), kGoldenHashFlowing);
  EXPECT_EQ(flowing_hash(1, 3000, BottomFriction::NaiveSign, false, 0), kGoldenHashFlowingSignLaw);
}

// The split of the contact list into the near list and the far block
// (touch_skin) changes no bit: with touch_skin 0 every pair open at a draw
// is a far pair, and thousands of them close before the next draw (their
// forces reach the gather through its full-order path); with 1 d there is
// no far block.
TEST(PaperScene, GoldenHashesHoldForAnyTouchSkin) {
  const int padded = DynamicsParams{}.padded_gather_min_disks;
  for (const int threads : {1, 2}) {
    const FlowingRun all_far =
        flowing_run(threads, 3000, BottomFriction::Implicit, true, padded, 0.0);
    std::printf("touch_skin 0, %d threads: %lld far pair contacts\n", threads,
                static_cast<long long>(all_far.far_pair_contacts));
    EXPECT_EQ(all_far.hash, kGoldenHashFlowing) << threads << " threads";
    EXPECT_GT(all_far.far_pair_contacts, 10000) << threads << " threads";
  }
  const FlowingRun padded_far = flowing_run(2, 3000, BottomFriction::Implicit, true, 0, 0.0);
  EXPECT_EQ(padded_far.hash, kGoldenHashFlowing);
  const FlowingRun sign_far = flowing_run(2, 3000, BottomFriction::NaiveSign, false, padded, 0.0);
  EXPECT_EQ(sign_far.hash, kGoldenHashFlowingSignLaw);
  EXPECT_GT(sign_far.far_pair_contacts, 10000);
  const FlowingRun no_far = flowing_run(1, 3000, BottomFriction::Implicit, true, padded, 1.0);
  EXPECT_EQ(no_far.hash, kGoldenHashFlowing);
  EXPECT_EQ(no_far.far_pair_contacts, 0);
}

// A flowing, rotating bed under the Hertz-Mindlin law: the same bits on 1
// and 2 threads, and a fixed hash (a change means the law's arithmetic or
// the engine's order changed; the test prints the new value).
constexpr std::uint64_t kGoldenHashHertz = 0xcbb6956de695e580ULL;

std::uint64_t hertz_flowing_hash(int threads) {
  DynamicsParams p;
  p.contact.law = ContactLaw::HertzMindlinTsuji;
  p.drag_force = 6e-2;
  p.rotation = true;
  p.threads = threads;
  Simulation sim(paper_scene(), p, paper_packing().state);
  sim.run(3000);
  EXPECT_GT(sim.intruder_x(0), 0.5);  // it moved
  return hash_state(sim.state());
}

TEST(PaperScene, GoldenHashOfFlowingBedUnderHertzMindlinIsIndependentOfThreads) {
  const std::uint64_t one = hertz_flowing_hash(1);
  const std::uint64_t two = hertz_flowing_hash(2);
  std::printf("hertz-mindlin flowing state hash after 3000 steps: 0x%016llx\n",
              static_cast<unsigned long long>(one));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, kGoldenHashHertz);
}

TEST(PaperScene, DragRunResumesBitIdentically) {
  DynamicsParams p;
  p.drag_force = 2.5e-2;
  p.threads = 2;
  Simulation first(paper_scene(), p, paper_packing().state);
  first.run(1000);
  Simulation resumed(paper_scene(), p, from_flat(to_flat(first.state())));
  first.run(1000);
  resumed.run(1000);
  EXPECT_GT(first.intruder_x(0), 0.0);
  EXPECT_EQ(hash_state(first.state()), hash_state(resumed.state()));
  EXPECT_EQ(first.intruder_fx(0), resumed.intruder_fx(0));
}

}  // namespace
}  // namespace granudrag::dem
