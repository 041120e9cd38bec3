// Periodic boundary, momentum conservation, intruder motion modes, rotation,
// the contact list and the neighbour list.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_util.h"

namespace granudrag::dem {
namespace {

// An oblique collision of a small and a large disk centred at x = xc.
State oblique_pair(const Scene& scene, double xc) {
  State st = make_state(scene, {{xc - 0.6, 0.1, false}, {xc + 0.6, -0.2, true}});
  st.vx[0] = 0.05;
  st.vy[0] = 0.01;
  st.vx[1] = -0.04;
  return st;
}

TEST(Boundaries, PairAcrossThePeriodicEdgeBehavesAsInTheMiddle) {
  const Scene scene = test::open_scene(12.0, 20.0, 1, 1);
  Simulation mid(scene, DynamicsParams{}, oblique_pair(scene, 0.0));
  Simulation edge(scene, DynamicsParams{}, oblique_pair(scene, 6.0));  // straddles x = +-6
  int contact_steps = 0;
  for (int k = 0; k < 400; ++k) {
    mid.run(1);
    edge.run(1);
    contact_steps += mid.contacts().empty() ? 0 : 1;
    ASSERT_EQ(mid.contacts().size(), edge.contacts().size());
  }
  EXPECT_GT(contact_steps, 20);
  const State a = mid.state(), b = edge.state();
  for (int i = 0; i < 2; ++i) {
    double dx = b.x[i] - a.x[i] - 6.0;
    dx -= 12.0 * std::round(dx / 12.0);
    EXPECT_NEAR(dx, 0.0, 1e-12);
    EXPECT_NEAR(b.y[i], a.y[i], 1e-12);
    EXPECT_NEAR(b.vx[i], a.vx[i], 1e-12);
    EXPECT_NEAR(b.vy[i], a.vy[i], 1e-12);
  }
  EXPECT_GT(std::fabs(a.vy[1]), 1e-4);  // the collision happened
}

TEST(Boundaries, MomentumIsConservedWithoutBottomFriction) {
  const Scene scene = test::open_scene(20.0, 15.0, 100, 100);  // no walls: open in y
  PackParams pp;
  State st = pack(scene, pp, 3).state;
  const CounterRng rng(RngStream::Velocity, 3, 0);
  for (std::size_t i = 0; i < st.size(); ++i) {
    st.vx[i] = 0.05 * (rng.uniform(2 * i) - 0.5);
    st.vy[i] = 0.05 * (rng.uniform(2 * i + 1) - 0.5);
  }
  auto momentum = [](const State& s, double& px, double& py, double& scale) {
    px = py = scale = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      px += s.mass[i] * s.vx[i];
      py += s.mass[i] * s.vy[i];
      scale += s.mass[i] * std::hypot(s.vx[i], s.vy[i]);
    }
  };
  double px0, py0, scale;
  momentum(st, px0, py0, scale);
  DynamicsParams p;
  p.bottom_friction = BottomFriction::Off;
  Simulation sim(scene, p, st);
  std::size_t contacts_seen = 0;
  for (int k = 0; k < 30; ++k) {
    sim.run(100);
    contacts_seen += sim.contacts().size();
  }
  const State end = sim.state();
  double px, py, unused;
  momentum(end, px, py, unused);
  EXPECT_GT(contacts_seen, 300u);
  EXPECT_NEAR(px, px0, 1e-13 * scale);
  EXPECT_NEAR(py, py0, 1e-13 * scale);
}

TEST(Boundaries, FreeIntrudersAccelerateAtFdragOverM) {
  Scene scene = test::open_scene(62.0, 60.0, 0, 0);
  scene.n_intruders = 2;
  for (const IntruderMotion mode : {IntruderMotion::RigidGroup, IntruderMotion::Independent}) {
    DynamicsParams p;
    p.intruder_motion = mode;
    p.drag_force = 0.025;
    Simulation sim(scene, p, make_state(scene, {}));
    sim.run(1000);
    const double t = sim.time();
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(sim.intruder_vx(k), 0.025 / 100.0 * t, 1e-12);
      EXPECT_NEAR(sim.intruder_x(k), 0.5 * 0.025 / 100.0 * t * t, 1e-10);  // unwrapped
    }
  }
}

TEST(Boundaries, RigidGroupSharesOneVelocityIndependentDoesNot) {
  Scene scene = test::open_scene(62.0, 60.0, 1, 0);
  scene.n_intruders = 2;  // at y = -10 and +10
  for (const IntruderMotion mode : {IntruderMotion::RigidGroup, IntruderMotion::Independent}) {
    DynamicsParams p;
    p.intruder_motion = mode;
    p.bottom_friction = BottomFriction::Off;
    State st = make_state(scene, {{6.0, 10.0, false}});  // a disk in front of the upper intruder
    st.vx[0] = -0.2;
    Simulation sim(scene, p, st);
    sim.run(300);
    const double v0 = sim.intruder_vx(0), v1 = sim.intruder_vx(1);
    EXPECT_LT(v1, 0.0);  // the disk pushed the upper intruder
    if (mode == IntruderMotion::RigidGroup) {
      EXPECT_EQ(v0, v1);
      EXPECT_NEAR(v1 * 200.0, sim.state().mass[0] * (-0.2 - sim.state().vx[0]),
                  1e-12);  // momentum to the pair
    } else {
      EXPECT_EQ(v0, 0.0);
      EXPECT_NEAR(v1 * 100.0, sim.state().mass[0] * (-0.2 - sim.state().vx[0]), 1e-12);
    }
  }
}

TEST(Boundaries, RotationSpinsBothDisksWithEqualContactImpulseMoments) {
  const Scene scene = test::open_scene(20.0, 20.0, 1, 1);
  DynamicsParams p;
  p.rotation = true;
  p.bottom_friction = BottomFriction::Off;
  Simulation sim(scene, p, oblique_pair(scene, 0.0));
  sim.run(400);
  const State s = sim.state();
  ASSERT_EQ(s.omega.size(), 2u);
  // Each disk gets the torque -r_i F_t: I_i w_i / r_i is the same for both.
  const double a = 0.5 * s.mass[0] * s.radius[0] * s.omega[0];
  const double b = 0.5 * s.mass[1] * s.radius[1] * s.omega[1];
  EXPECT_GT(std::fabs(a), 1e-5);
  EXPECT_NEAR(a, b, 1e-12 * std::fabs(a));
  // Without rotation the same collision leaves no spin and different velocities.
  Simulation flat(scene, DynamicsParams{}, oblique_pair(scene, 0.0));
  flat.run(400);
  EXPECT_TRUE(flat.state().omega.empty());
  EXPECT_GT(std::fabs(flat.state().vy[0] - s.vy[0]), 1e-6);
}

TEST(Boundaries, ContactListMatchesForcesAndBruteForce) {
  Scene scene = test::open_scene(30.0, 30.0, 250, 250);
  scene.walls = true;
  scene.n_intruders = 1;
  const State packed = pack(scene, PackParams{}, 11).state;
  DynamicsParams p;
  p.drag_force = 0.05;
  Simulation sim(scene, p, packed);
  sim.run(1500);
  const State s = sim.state();
  const auto contacts = sim.contacts();
  // Brute force count of overlapping pairs (excluding wall-wall).
  std::size_t brute = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.kind[i] == 1 && s.kind[j] == 1) continue;
      if (test::distance(s, i, j) < s.radius[i] + s.radius[j]) ++brute;
    }
  EXPECT_EQ(contacts.size(), brute);
  EXPECT_GT(brute, 300u);
  // Forces of the contact list add up to each particle's contact force.
  std::vector<double> fx(s.size(), 0.0), fy(s.size(), 0.0);
  for (const ContactRecord& c : contacts) {
    fx[c.i] += c.fx;
    fy[c.i] += c.fy;
    fx[c.j] -= c.fx;
    fy[c.j] -= c.fy;
    EXPECT_NEAR(std::hypot(c.branch_x, c.branch_y), s.radius[c.i] + s.radius[c.j] - c.overlap,
                1e-12);
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == 1) continue;
    EXPECT_NEAR(fx[i], s.fx[i], 1e-12);
    EXPECT_NEAR(fy[i], s.fy[i], 1e-12);
  }
}

// The rebuild schedule never changes results: pairs out of contact add +0.
TEST(Boundaries, ResultsDoNotDependOnTheVerletSkin) {
  Scene scene = test::open_scene(30.0, 30.0, 250, 250);
  scene.walls = true;
  scene.n_intruders = 1;
  const State packed = pack(scene, PackParams{}, 5).state;
  std::uint64_t hashes[2];
  std::int64_t rebuilds[2];
  const double skins[2] = {0.1, 0.6};
  for (int k = 0; k < 2; ++k) {
    DynamicsParams p;
    p.drag_force = 0.05;
    p.neighbor_skin = skins[k];
    p.intruder_skin = 2.0 * skins[k];
    Simulation sim(scene, p, packed);
    sim.run(1500);
    hashes[k] = hash_state(sim.state());
    rebuilds[k] = sim.neighbor_rebuilds();
  }
  EXPECT_NE(rebuilds[0], rebuilds[1]);
  EXPECT_EQ(hashes[0], hashes[1]);
}

// Nor does the contact list the pair loop runs over: drawn with a tiny
// skin and forced to (redrawn often), with the default one (neighbor_skin /
// 5), equal to the candidate list (every draw a rebuild), or with the tiny
// skin left to the rule that falls back to the candidate list when draws
// come too often; on rotating disks whose springs cross every draw. A
// contact_skin outside (0, neighbor_skin] that is not 0 (the default), or a
// negative contact_draw_min_steps, is refused.
TEST(Boundaries, ResultsDoNotDependOnTheContactSkin) {
  Scene scene = test::open_scene(30.0, 30.0, 250, 250);
  scene.walls = true;
  scene.n_intruders = 1;
  const State packed = pack(scene, PackParams{}, 5).state;
  struct Case {
    double skin;
    int min_steps;
  };
  const Case cases[4] = {{0.01, 0}, {0.0, 15}, {0.3, 15}, {0.01, 15}};
  std::uint64_t hashes[4];
  std::int64_t draws[4], rebuilds[4];  // over the second half of the run
  for (int k = 0; k < 4; ++k) {
    DynamicsParams p;
    p.drag_force = 0.05;
    p.rotation = true;
    p.contact_skin = cases[k].skin;
    p.contact_draw_min_steps = cases[k].min_steps;
    Simulation sim(scene, p, packed);
    sim.run(1000);
    draws[k] = -sim.contact_list_draws();
    rebuilds[k] = -sim.neighbor_rebuilds();
    sim.run(1000);
    hashes[k] = hash_state(sim.state());
    draws[k] += sim.contact_list_draws();
    rebuilds[k] += sim.neighbor_rebuilds();
    EXPECT_LE(sim.neighbor_pairs(), sim.candidate_pairs());
  }
  EXPECT_GT(rebuilds[0], 3);
  EXPECT_GT(draws[0], 2 * draws[1]);  // the tiny skin redraws often
  EXPECT_GT(draws[1], rebuilds[1]);   // the default draws between builds
  EXPECT_EQ(draws[2], rebuilds[2]);   // no draw between them
  EXPECT_EQ(draws[3], rebuilds[3]);   // the rule gave the tiny skin up
  for (int k = 1; k < 4; ++k) EXPECT_EQ(hashes[k], hashes[0]) << k;
  for (double bad : {-0.1, 0.31}) {
    DynamicsParams p;
    p.contact_skin = bad;
    EXPECT_THROW(Simulation(scene, p, packed), std::invalid_argument) << bad;
  }
  DynamicsParams p;
  p.contact_draw_min_steps = -1;
  EXPECT_THROW(Simulation(scene, p, packed), std::invalid_argument);
}

}  // namespace
}  // namespace granudrag::dem
