// The stuck / moving verdicts at 1% either side of a yield force that is
// known exactly: one disk on the bottom under a constant force F, whose
// yield force is mu_b m g (paper Eq. 1, second line). The engine and the
// detector of the drag stages (analysis::check_stop with its defaults:
// stuck when it moved less than 0.01 d over the last 500 t0, i.e. at rest;
// analysis::classify_drag on the window) are run together on the disk's
// trajectory.
//   - F = 0.99 mu_b m g: the implicit friction holds the disk exactly still,
//     so the detector must call it stuck at every check, never creeping or
//     moving; with the explicit sign law it jitters and must still be stuck.
//   - F = 1.01 mu_b m g: the disk accelerates at a = 0.01 mu_b g, so it
//     moves a W (t - W/2) in the window W = 500 t0 before t. With the
//     default threshold s = 0.01 d that exceeds s from the first window on
//     (t* = s/(a W) + W/2 = 350 t0 < W): never stuck. A rule with s = 1 d
//     would call it stuck until t* = 10250 t0 and moving (not creeping)
//     after; that flip is checked too, as the check of the window's
//     arithmetic.
// A granular bed has no exactly known F_Y; this is the sharpest check that
// the verdict flips where the threshold says and not before or after.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../dem/dem_test_util.h"
#include "analysis/steady.h"
#include "dem/dem.h"

namespace granudrag {
namespace {

constexpr double kMuBG = 0.2 * 1e-4;  // mu_b g, d/t0^2 (the paper's mu_b = 0.2, g = 1e-4)

struct Trajectory {
  std::vector<double> x;  // unwrapped x of the disk, one sample per `interval`
  double interval = 0;    // t0
};

Trajectory lone_disk(double force, dem::BottomFriction law, double t_end) {
  const dem::Scene scene = dem::test::open_scene(50.0, 50.0, 1, 0);
  const dem::State start = dem::make_state(scene, {{-20.0, 0.0, false}});
  dem::DynamicsParams p;
  p.bottom_friction = law;
  dem::Simulation sim(scene, p, start);
  sim.set_external_force(0, force, 0.0);
  const std::int64_t per_sample = static_cast<std::int64_t>(std::llround(1.0 / sim.dt()));
  Trajectory t;
  t.interval = static_cast<double>(per_sample) * sim.dt();
  double unwrapped = sim.state().x[0], last = unwrapped;
  t.x.push_back(unwrapped);
  while (sim.time() < t_end) {
    sim.run(per_sample);
    const double now = sim.state().x[0];
    double step = now - last;  // |step| << lx / 2: unwrap by the minimum image
    if (step > 0.5 * scene.lx) step -= scene.lx;
    if (step < -0.5 * scene.lx) step += scene.lx;
    unwrapped += step;
    last = now;
    t.x.push_back(unwrapped);
  }
  return t;
}

analysis::StopDecision check_at(const Trajectory& t, double time,
                                const analysis::StopOptions& options = {}) {
  const std::size_t n = static_cast<std::size_t>(time / t.interval) + 1;
  return analysis::check_stop(std::span<const double>(t.x.data(), std::min(n, t.x.size())),
                              t.interval, options);
}

TEST(DetectorThreshold, OnePercentBelowYieldIsStuckAtEveryCheck) {
  const Trajectory t = lone_disk(0.99 * kMuBG, dem::BottomFriction::Implicit, 12000.0);
  for (double time = 750.0; time <= 12000.0; time += 250.0) {
    const analysis::StopDecision d = check_at(t, time);
    ASSERT_EQ(d.verdict, analysis::StopVerdict::Stuck) << "at t = " << time;
    EXPECT_EQ(d.recent_displacement, 0.0);  // not creeping: exactly still
  }
  const analysis::Classification c = analysis::classify_drag(t.x, t.interval);
  EXPECT_EQ(c.state, analysis::DragState::Stuck);
  EXPECT_EQ(c.displacement, 0.0);
}

TEST(DetectorThreshold, OnePercentBelowYieldWithTheSignLawJittersButIsStuck) {
  const Trajectory t = lone_disk(0.99 * kMuBG, dem::BottomFriction::NaiveSign, 12000.0);
  double largest = 0.0;
  for (double time = 750.0; time <= 12000.0; time += 250.0) {
    const analysis::StopDecision d = check_at(t, time);
    ASSERT_EQ(d.verdict, analysis::StopVerdict::Stuck) << "at t = " << time;
    largest = std::max(largest, std::fabs(d.recent_displacement));
  }
  std::printf("sign law at 0.99 mu_b m g: largest displacement in a 500 t0 window %.3e d\n",
              largest);
  EXPECT_LT(largest, 1e-3);
  EXPECT_EQ(analysis::classify_drag(t.x, t.interval).state, analysis::DragState::Stuck);
}

TEST(DetectorThreshold, OnePercentAboveYieldIsNeverStuck) {
  const Trajectory t = lone_disk(1.01 * kMuBG, dem::BottomFriction::Implicit, 14000.0);
  for (double time = 750.0; time <= 14000.0; time += 250.0) {
    const analysis::StopDecision d = check_at(t, time);
    ASSERT_NE(d.verdict, analysis::StopVerdict::Stuck) << "at t = " << time;
  }
  // The window before t = 750 t0 holds a (750^2 - 250^2) / 2 = 0.05 d, five
  // times the threshold.
  EXPECT_NEAR(check_at(t, 750.0).recent_displacement, 0.05, 0.002);
}

TEST(DetectorThreshold, OnePercentAboveYieldTurnsMovingWhenTheWindowHoldsOneDiameter) {
  const double a = 0.01 * kMuBG;
  const Trajectory t = lone_disk(1.01 * kMuBG, dem::BottomFriction::Implicit, 14000.0);
  analysis::StopOptions coarse;
  coarse.stuck_displacement = 1.0;
  // The stop rule's window is a whole number of samples: ceil(500 t0 / interval).
  const double window = std::ceil(500.0 / t.interval - 1e-9) * t.interval;
  const double t_flip = 1.0 / (a * window) + 0.5 * window;  // ~10250 t0
  // The trajectory is the analytic one: x - x0 = a t^2 / 2.
  const double t_end = static_cast<double>(t.x.size() - 1) * t.interval;
  EXPECT_NEAR(t.x.back() - t.x.front(), 0.5 * a * t_end * t_end, 1e-6 * 0.5 * a * t_end * t_end);
  // Stuck up to t*, not stuck from t* on (within two samples of the stop rule).
  const analysis::StopDecision before = check_at(t, t_flip - 2.0 * t.interval - 1.0, coarse);
  const analysis::StopDecision after = check_at(t, t_flip + 2.0 * t.interval + 1.0, coarse);
  std::printf("1.01 mu_b m g: window displacement %.4f d before t* = %.0f t0, %.4f d after\n",
              before.recent_displacement, t_flip, after.recent_displacement);
  EXPECT_EQ(before.verdict, analysis::StopVerdict::Stuck);
  EXPECT_NE(after.verdict, analysis::StopVerdict::Stuck);
  for (double time = 750.0; time < t_flip - 10.0; time += 250.0)
    EXPECT_EQ(check_at(t, time, coarse).verdict, analysis::StopVerdict::Stuck) << "at t = " << time;
  // On the last 2000 t0 the classifier calls it moving, and accelerating:
  // not creeping.
  const std::size_t w = static_cast<std::size_t>(2000.0 / t.interval);
  const analysis::Classification c =
      analysis::classify_drag(std::span<const double>(t.x.data() + t.x.size() - w, w), t.interval);
  std::printf("classifier on the last 2000 t0: %s (%s), V = %.4e +- %.1e d/t0\n",
              analysis::to_string(c.state), analysis::to_string(c.reason), c.velocity.mean,
              c.velocity.std_error);
  EXPECT_EQ(c.state, analysis::DragState::Moving) << analysis::to_string(c.reason);
  EXPECT_EQ(c.reason, analysis::StateReason::Accelerating);
}

}  // namespace
}  // namespace granudrag
