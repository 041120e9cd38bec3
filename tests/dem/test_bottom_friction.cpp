// Bottom friction -mu_b m g v/|v| (paper Eq. 1), treated implicitly.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_util.h"

namespace granudrag::dem {
namespace {

constexpr double kMuG = 0.2 * 1e-4;  // mu_b g, d/t0^2

struct Lone {
  Scene scene = test::open_scene(50.0, 50.0, 1, 0);
  State state = make_state(scene, {{-20.0, 0.0, false}});
};

TEST(BottomFriction, LaunchedDiskStopsAfterTheCoulombDistanceAndStays) {
  Lone l;
  const double v0 = 0.02;
  l.state.vx[0] = v0 * 0.6;
  l.state.vy[0] = v0 * 0.8;
  Simulation sim(l.scene, DynamicsParams{}, l.state);
  const double expected = v0 * v0 / (2.0 * kMuG);  // 10 d
  const double t_stop = v0 / kMuG;                 // 1000 t0
  sim.run(static_cast<std::int64_t>(1.01 * t_stop / sim.dt()));
  State s = sim.state();
  const double travelled = std::hypot(s.x[0] + 20.0, s.y[0]);
  std::printf("stopping distance %.9f d, expected %.9f d\n", travelled, expected);
  EXPECT_NEAR(travelled / expected, 1.0, 1e-3);
  EXPECT_EQ(s.vx[0], 0.0);
  EXPECT_EQ(s.vy[0], 0.0);
  const double x_rest = s.x[0], y_rest = s.y[0];
  sim.run(5000);
  s = sim.state();
  EXPECT_EQ(s.x[0], x_rest);  // exactly at rest
  EXPECT_EQ(s.y[0], y_rest);
  EXPECT_EQ(s.vx[0], 0.0);
}

TEST(BottomFriction, ForceBelowThresholdMovesNothing) {
  Lone l;
  Simulation sim(l.scene, DynamicsParams{}, l.state);
  sim.set_external_force(0, 0.99 * kMuG * 0.6, 0.99 * kMuG * 0.8);  // |F| = 0.99 mu_b m g
  sim.run(20000);
  const State s = sim.state();
  EXPECT_EQ(s.x[0], -20.0);
  EXPECT_EQ(s.y[0], 0.0);
  EXPECT_EQ(s.vx[0], 0.0);
  EXPECT_EQ(s.vy[0], 0.0);
}

TEST(BottomFriction, ForceAboveThresholdAcceleratesAtTheNetRate) {
  Lone l;
  Simulation sim(l.scene, DynamicsParams{}, l.state);
  const double f = 3.0 * kMuG;
  sim.set_external_force(0, f, 0.0);
  sim.run(10000);
  const State s = sim.state();
  const double a_expected = (f - kMuG) / 1.0;
  EXPECT_NEAR(s.vx[0] / sim.time(), a_expected, 1e-9 * a_expected);
  EXPECT_NEAR((s.x[0] + 20.0) / (0.5 * sim.time() * sim.time()), a_expected, 1e-9 * a_expected);
  EXPECT_EQ(s.vy[0], 0.0);
}

// A force set between two runs acts from the first step of the second
// (the engine kicks a step ahead within one run, never across runs).
TEST(BottomFriction, ForceSetBetweenRunsActsFromTheNextStep) {
  Lone l;
  Simulation sim(l.scene, DynamicsParams{}, l.state);
  sim.run(3000);
  EXPECT_EQ(sim.state().vx[0], 0.0);
  const double t1 = sim.time();
  const double f = 3.0 * kMuG;
  sim.set_external_force(0, f, 0.0);
  sim.run(10000);
  const State s = sim.state();
  const double a_expected = (f - kMuG) / 1.0, t = sim.time() - t1;
  EXPECT_NEAR(s.vx[0] / t, a_expected, 1e-9 * a_expected);
  EXPECT_NEAR((s.x[0] + 20.0) / (0.5 * t * t), a_expected, 1e-9 * a_expected);
}

TEST(BottomFriction, NaiveSignLawJittersUnderASubThresholdForce) {
  Lone l;
  DynamicsParams p;
  p.bottom_friction = BottomFriction::NaiveSign;
  Simulation sim(l.scene, p, l.state);
  sim.set_external_force(0, 0.5 * kMuG, 0.0);
  sim.run(2000);
  const State s = sim.state();
  // The explicit law never reaches v = 0: the disk creeps and oscillates.
  EXPECT_NE(s.x[0], -20.0);
  EXPECT_GT(std::fabs(s.vx[0]) + std::fabs(s.x[0] + 20.0), 1e-9);
}

}  // namespace
}  // namespace granudrag::dem
