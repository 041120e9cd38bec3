// Tests of transient removal on its own, the drag-state classifier, the
// online stop rule and the lift sign convention, on synthetic traces.
// Units: lengths in d, times in t0, one sample per t0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "analysis/steady.h"
#include "synthetic_series.h"

namespace ga = granudrag::analysis;

namespace {

using granudrag::testing::ar1;

// Positions x_0 = 0, x_{i+1} = x_i + v_i dt.
std::vector<double> integrate(const std::vector<double>& v, double dt) {
  std::vector<double> x(v.size() + 1, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) x[i + 1] = x[i] + v[i] * dt;
  return x;
}

double binomial_tol(double p, int n) {
  return 3.0 * std::sqrt(p * (1.0 - p) / n);
}

}  // namespace

TEST(Truncation, MserFindsStepTransient) {
  // 300 samples offset by +5 sigma, then 3000 stationary samples (AR(1),
  // phi 0.5): MSER-5 never keeps a transient sample and cuts at most a few
  // batches too late; in most cases exactly at 300.
  std::mt19937_64 rng(101);
  int exact = 0;
  constexpr int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    auto x = ar1(rng, 3300, 0.5, 1.0);
    for (std::size_t i = 0; i < 300; ++i) x[i] += 5.0;
    const auto t = ga::mser_truncation(x);
    EXPECT_GE(t.start, 300u);
    EXPECT_LE(t.start, 400u);
    exact += t.start == 300 ? 1 : 0;
  }
  std::printf("[stat] MSER-5 cut exactly at the step end in %d/%d\n", exact, seeds);
  EXPECT_GE(exact, seeds / 2);
}

TEST(Truncation, StationarySeriesBarelyTruncated) {
  // No transient: the median truncation is a small fraction of the series.
  std::mt19937_64 rng(102);
  std::vector<double> starts;
  for (int s = 0; s < 200; ++s) {
    const auto x = ar1(rng, 4000, 0.9, 1.0);
    starts.push_back(static_cast<double>(ga::detect_transient(x).start));
  }
  std::nth_element(starts.begin(), starts.begin() + 100, starts.end());
  std::printf("[stat] median MSER-5 truncation of a stationary AR(1) series: %.0f / 4000\n",
              starts[100]);
  EXPECT_LT(starts[100], 400.0);
}

TEST(Truncation, ChoderaFindsStepTransient) {
  std::mt19937_64 rng(103);
  int good = 0;
  constexpr int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    auto x = ar1(rng, 2000, 0.5, 1.0);
    for (std::size_t i = 0; i < 200; ++i) x[i] += 5.0;
    ga::TruncationOptions opt;
    opt.method = ga::TruncationMethod::Chodera;
    opt.chodera_candidates = 200;  // stride 5
    const auto t = ga::detect_transient(x, opt);
    // Chodera's objective tolerates the last few transient samples: a cut
    // one candidate (5 samples) early is accepted.
    good += (t.start >= 195 && t.start <= 260) ? 1 : 0;
  }
  std::printf("[stat] Chodera cut within [195, 260] in %d/%d\n", good, seeds);
  EXPECT_GE(good, seeds * 90 / 100);
}

TEST(Velocity, FromPositions) {
  const std::vector<double> x{0.0, 0.5, 1.5, 1.0};
  const auto v = ga::velocity_from_positions(x, 0.5);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], -1.0);
}

// ----------------------------------------------------------- classifier

TEST(Classifier, StuckTrace) {
  // Jitter (0.2 d) plus a creep of 0.6 d over 2000 t0: net below a 1 d
  // threshold => stuck.
  std::mt19937_64 rng(201);
  ga::ClassifierOptions opt;
  opt.stuck_displacement = 1.0;
  for (int s = 0; s < 200; ++s) {
    auto x = ar1(rng, 2001, 0.9, 0.05);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.6 * static_cast<double>(i) / 2000.0;
    const auto c = ga::classify_drag(x, 1.0, opt);
    ASSERT_EQ(c.state, ga::DragState::Stuck) << "seed " << s << " disp " << c.displacement;
    EXPECT_EQ(c.reason, ga::StateReason::NetDisplacementBelowThreshold);
  }
}

TEST(Classifier, MovingTrace) {
  // V = 0.05 d/t0 with AR(1) velocity noise (phi 0.9, sigma 0.5 V), 2000 t0.
  std::mt19937_64 rng(202);
  constexpr int seeds = 200;
  int moving = 0;
  int covered = 0;
  for (int s = 0; s < seeds; ++s) {
    auto v = ar1(rng, 2000, 0.9, 0.025);
    for (double& e : v) e += 0.05;
    const auto c = ga::classify_drag(integrate(v, 1.0), 1.0);
    moving += c.state == ga::DragState::Moving ? 1 : 0;
    covered += (c.velocity.ci_lo <= 0.05 && 0.05 <= c.velocity.ci_hi) ? 1 : 0;
  }
  std::printf("[stat] moving trace: moving %.3f, V covered %.3f\n",
              static_cast<double>(moving) / seeds, static_cast<double>(covered) / seeds);
  // Misclassification only via a false Geweke failure with z > 0 (~5%).
  EXPECT_GE(moving, seeds * 90 / 100);
  EXPECT_NEAR(static_cast<double>(covered) / seeds, 0.95, binomial_tol(0.95, seeds));
}

TEST(Classifier, DeceleratingTraceIsCreeping) {
  // V(t) = 0.05 exp(-t / 1000): travels ~43 d in 2000 t0 while slowing down.
  std::mt19937_64 rng(203);
  constexpr int seeds = 200;
  int creeping = 0;
  for (int s = 0; s < seeds; ++s) {
    auto v = ar1(rng, 2000, 0.9, 0.01);
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] += 0.05 * std::exp(-static_cast<double>(i) / 1000.0);
    const auto c = ga::classify_drag(integrate(v, 1.0), 1.0);
    creeping += c.state == ga::DragState::Creeping ? 1 : 0;
  }
  EXPECT_GE(creeping, seeds * 98 / 100);
}

TEST(Classifier, ZeroDriftWanderIsCreeping) {
  // Zero-mean velocity (phi 0.9, sigma 0.05 d/t0): the pair wanders ~10 d
  // but V is not resolved from zero; the interval excludes 0 only in ~5%.
  std::mt19937_64 rng(204);
  int not_stuck = 0;
  int creeping = 0;
  for (int s = 0; s < 300; ++s) {
    const auto v = ar1(rng, 2000, 0.9, 0.05);
    const auto c = ga::classify_drag(integrate(v, 1.0), 1.0);
    if (c.state == ga::DragState::Stuck) continue;
    ++not_stuck;
    if (c.state == ga::DragState::Creeping) {
      ++creeping;
      EXPECT_TRUE(c.reason == ga::StateReason::VelocityNotResolved ||
                  c.reason == ga::StateReason::Decelerating);
    }
  }
  ASSERT_GT(not_stuck, 250);
  const double rate = static_cast<double>(creeping) / not_stuck;
  std::printf("[stat] zero-drift wander: creeping %.3f of %d non-stuck\n", rate, not_stuck);
  EXPECT_GE(rate, 0.90);
}

TEST(Classifier, StuckThresholdIsAParameter) {
  std::vector<double> x(1001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.5e-3 * static_cast<double>(i);  // 1.5 d
  ga::ClassifierOptions opt;
  EXPECT_NE(ga::classify_drag(x, 1.0, opt).state, ga::DragState::Stuck);
  opt.stuck_displacement = 2.0;
  EXPECT_EQ(ga::classify_drag(x, 1.0, opt).state, ga::DragState::Stuck);
}

// ----------------------------------------------------------- stop rule

// V(t) = mu (1 - exp(-t/50)) + AR(1) (phi 0.9, sigma 0.3 mu). The 2% target
// needs N* = 2 tau_int (sigma/mu)^2 / 0.02^2 = 19 * 0.09 / 4e-4 = 4275
// production samples, plus the ~120 truncated: the rule is called every 200.
TEST(StopRule, StopsWhenTargetErrorReached) {
  std::mt19937_64 rng(301);
  constexpr int seeds = 100;
  const double mu = 0.05;
  std::vector<double> stops;
  int within = 0;
  for (int s = 0; s < seeds; ++s) {
    auto v = ar1(rng, 20000, 0.9, 0.3 * mu);
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] += mu * (1.0 - std::exp(-static_cast<double>(i) / 50.0));
    const auto x = integrate(v, 1.0);
    std::size_t stop = 0;
    for (std::size_t n = 201; n <= x.size(); n += 200) {
      const auto d = ga::check_stop(std::span<const double>(x).first(n), 1.0);
      ASSERT_NE(d.verdict, ga::StopVerdict::Stuck);
      if (d.verdict == ga::StopVerdict::Converged) {
        stop = n;
        EXPECT_LE(d.relative_error, 0.02);
        within += std::fabs(d.velocity.mean.mean - mu) <= 1.96 * d.velocity.mean.std_error ? 1 : 0;
        break;
      }
    }
    ASSERT_GT(stop, 0u) << "seed " << s << " never converged";
    // Per seed, the estimated error is itself uncertain (~15% on se).
    EXPECT_GE(stop, 2000u);
    EXPECT_LE(stop, 12000u);
    stops.push_back(static_cast<double>(stop));
  }
  std::nth_element(stops.begin(), stops.begin() + seeds / 2, stops.end());
  const double median = stops[seeds / 2];
  std::printf(
      "[stat] stop rule: median stop %.0f samples (expected ~4400), V within 1.96 se %d/%d\n",
      median, within, seeds);
  EXPECT_GT(median, 3900.0);
  EXPECT_LT(median, 5400.0);
  // Optional stopping costs a little coverage: accept >= 88%.
  EXPECT_GE(within, 88);
}

// The default classifier: an arrested pair (constant x) is stuck, a creep of
// 0.6 d over 2000 t0 (3e-4 d/t0, which a 1 d threshold calls stuck) is not.
TEST(Classifier, AtRestIsStuckASlowCreepIsNot) {
  std::vector<double> rest(2001, 12.5), creep(2001);
  for (std::size_t i = 0; i < creep.size(); ++i) creep[i] = 3e-4 * static_cast<double>(i);
  EXPECT_EQ(ga::classify_drag(rest, 1.0).state, ga::DragState::Stuck);
  EXPECT_NE(ga::classify_drag(creep, 1.0).state, ga::DragState::Stuck);
}

TEST(StopRule, StuckRunStopsAfterOneWindow) {
  std::mt19937_64 rng(302);
  ga::StopOptions opt;
  opt.stuck_displacement = 1.0;  // a jittering trace, no net motion
  for (int s = 0; s < 50; ++s) {
    const auto x = ar1(rng, 5001, 0.9, 0.1);
    std::size_t stop = 0;
    for (std::size_t n = 101; n <= x.size(); n += 100) {
      const auto d = ga::check_stop(std::span<const double>(x).first(n), 1.0, opt);
      if (d.verdict != ga::StopVerdict::Continue) {
        ASSERT_EQ(d.verdict, ga::StopVerdict::Stuck);
        stop = n;
        break;
      }
    }
    // Default window 500 t0: the first call with elapsed >= 500 is n = 501.
    EXPECT_EQ(stop, 501u);
  }
}

TEST(StopRule, ArrestedRunStopsStuck) {
  // Moves at 0.05 d/t0 (velocity noise sigma 0.05, too noisy to converge
  // within 1000 t0) for 1000 t0, then stops dead. The last 500 t0 hold less
  // than 0.01 d only once they hardly reach back into the motion: elapsed
  // ~1500 t0.
  std::mt19937_64 rng(303);
  for (int s = 0; s < 20; ++s) {
    auto v = ar1(rng, 4000, 0.9, 0.05);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = i < 1000 ? v[i] + 0.05 : 0.0;
    const auto x = integrate(v, 1.0);
    std::size_t stop = 0;
    for (std::size_t n = 21; n <= x.size(); n += 20) {
      const auto d = ga::check_stop(std::span<const double>(x).first(n), 1.0);
      if (d.verdict == ga::StopVerdict::Stuck) {
        stop = n;
        break;
      }
      ASSERT_EQ(d.verdict, ga::StopVerdict::Continue) << "n = " << n;
    }
    // Checks every 20 t0: the first with the window clear of the motion.
    EXPECT_GE(stop, 1481u);
    EXPECT_LE(stop, 1521u);
  }
}

// Creeps a 1 d / 500 t0 rule calls stuck, from 1e-3 down to 4e-5 d/t0 (the
// band just above F_Y), keep the run going; 1e-5 d/t0 (0.005 d per window)
// is below what the default rule resolves and stops it.
TEST(StopRule, ACreepKeepsTheRunGoingUntilItIsAtRest) {
  for (double v : {1e-3, 2e-4, 4e-5, 1e-5}) {
    std::vector<double> x(3001);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = v * static_cast<double>(i);
    bool stuck = false;
    for (std::size_t n = 101; n <= x.size() && !stuck; n += 100)
      stuck = ga::check_stop(std::span<const double>(x).first(n), 1.0).verdict ==
              ga::StopVerdict::Stuck;
    EXPECT_EQ(stuck, v < 2e-5) << "V = " << v;
  }
}

TEST(StopRule, SlowButSteadyRunIsNotStuck) {
  // 2.5 d per 500 t0 (V = 0.005 d/t0) never triggers Stuck.
  std::vector<double> x(3001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.005 * static_cast<double>(i);
  for (std::size_t n = 101; n <= x.size(); n += 100) {
    EXPECT_NE(ga::check_stop(std::span<const double>(x).first(n), 1.0).verdict,
              ga::StopVerdict::Stuck);
  }
}

// ----------------------------------------------------------- lift

TEST(Lift, SignConvention) {
  // Upper intruder pulled down (F_y < 0) and lower pulled up (F_y > 0):
  // both are attracted, lift > 0 for both.
  const std::vector<double> fy_upper(100, -0.003);
  const std::vector<double> fy_lower(100, +0.002);
  EXPECT_NEAR(ga::mean_lift(fy_upper, ga::IntruderSide::Upper).mean, 0.003, 1e-15);
  EXPECT_NEAR(ga::mean_lift(fy_lower, ga::IntruderSide::Lower).mean, 0.002, 1e-15);
  // Repulsion: the same forces read on the other side give negative lift.
  EXPECT_NEAR(ga::mean_lift(fy_upper, ga::IntruderSide::Lower).mean, -0.003, 1e-15);
  const auto pair = ga::mean_lift_pair(fy_upper, fy_lower);
  EXPECT_NEAR(pair.symmetric.mean, 0.0025, 1e-15);
}

TEST(Lift, CoverageWithCorrelatedForces) {
  // Lift 0.002 on both; the force noises are anti-correlated between the
  // intruders (coefficient -0.5), AR(1) phi = 0.9, sigma = 0.01, N = 5000.
  std::mt19937_64 rng(401);
  constexpr int seeds = 300;
  int cov_upper = 0;
  int cov_sym = 0;
  for (int s = 0; s < seeds; ++s) {
    const auto a = ar1(rng, 5000, 0.9, 0.01);
    const auto b = ar1(rng, 5000, 0.9, 0.01);
    std::vector<double> fu(5000);
    std::vector<double> fl(5000);
    for (std::size_t i = 0; i < fu.size(); ++i) {
      fu[i] = -0.002 + a[i];
      fl[i] = 0.002 - 0.5 * a[i] + std::sqrt(0.75) * b[i];
    }
    const auto p = ga::mean_lift_pair(fu, fl);
    cov_upper += (p.upper.ci_lo <= 0.002 && 0.002 <= p.upper.ci_hi) ? 1 : 0;
    cov_sym += (p.symmetric.ci_lo <= 0.002 && 0.002 <= p.symmetric.ci_hi) ? 1 : 0;
  }
  std::printf("[stat] lift coverage: upper %.3f symmetric %.3f\n",
              static_cast<double>(cov_upper) / seeds, static_cast<double>(cov_sym) / seeds);
  EXPECT_NEAR(static_cast<double>(cov_upper) / seeds, 0.95, binomial_tol(0.95, seeds));
  EXPECT_NEAR(static_cast<double>(cov_sym) / seeds, 0.95, binomial_tol(0.95, seeds));
}

TEST(Lift, MismatchedLengthsThrow) {
  const std::vector<double> a(10, 0.0);
  const std::vector<double> b(11, 0.0);
  EXPECT_THROW(ga::mean_lift_pair(a, b), std::invalid_argument);
}

// ----------------------------------------------------------- error against run length

// A steady V with AR(1) noise (phi 0.9, tau_int = 9.5 samples, sigma 0.3 mu):
// se(V)/V = sqrt(2 tau_int) sigma / (mu sqrt(N)), so the curve falls like
// 1/sqrt(length): 0.5 per factor 4 in length, and 0.0042 at N = 1e5.
TEST(ErrorCurve, FallsLikeOneOverTheRootOfTheLength) {
  std::mt19937_64 rng(311);
  const double mu = 0.05;
  auto v = ar1(rng, 100000, 0.9, 0.3 * mu);
  for (double& x : v) x += mu;
  const auto x = integrate(v, 1.0);
  const auto curve = ga::error_against_length(x, 1.0, 500.0);
  ASSERT_GE(curve.size(), 14u);
  EXPECT_NEAR(curve.back().length, 100000.0, 1.0);
  // sigma of AR(1) with innovation 0.3 mu: ar1's sigma is the marginal one.
  const double expected = std::sqrt(2.0 * 9.5) * 0.3 / std::sqrt(1e5);
  EXPECT_NEAR(curve.back().relative_error, expected, 0.25 * expected);
  // Lengths grow by sqrt(2): four steps are a factor 4, the error halves.
  for (std::size_t i = 4; i + 5 < curve.size(); i += 4) {  // the last entry is the whole run
    const double ratio = curve[i + 4].relative_error / curve[i].relative_error;
    EXPECT_GT(ratio, 0.3) << "from " << curve[i].length;
    EXPECT_LT(ratio, 0.75) << "from " << curve[i].length;
    EXPECT_NEAR(curve[i + 4].length / curve[i].length, 4.0, 0.01);
  }
  for (const auto& e : curve) EXPECT_NEAR(e.velocity, mu, 10 * e.relative_error * mu + 1e-3);
}

// A speed that keeps rising (by half over 2e4 samples) never passes as
// steady once the rise over the half of the window the stationarity cut may
// keep is well above the noise of its mean (from 8000 samples on: 10%
// against se ~1%). Over shorter windows the same ramp can pass: that is why
// drag.min_time exists (docs/steady-state.md, Long runs).
TEST(StopRule, ARampNeverCountsAsSteady) {
  std::mt19937_64 rng(312);
  for (int s = 0; s < 5; ++s) {
    const double mu = 0.05;
    auto v = ar1(rng, 20000, 0.9, 0.05 * mu);
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] += mu * (0.5 + 0.5 * static_cast<double>(i) / static_cast<double>(v.size()));
    const auto x = integrate(v, 1.0);
    for (std::size_t n = 8001; n <= x.size(); n += 500) {
      const auto d = ga::check_stop(std::span<const double>(x).first(n), 1.0);
      ASSERT_NE(d.verdict, ga::StopVerdict::Converged)
          << "seed " << s << " at " << n << " z " << d.velocity.stationarity.z << " start "
          << d.velocity.truncation.start;
    }
  }
}

// The steady verdict: the first failing condition names the quality, a run
// its own stop rule found at rest is stuck whatever the classifier says, and
// only a quality of steady with |z| < 1.96 is a steady speed.
TEST(SteadyVerdict, TheFirstFailingConditionNamesTheQuality) {
  ga::Classification moving;
  moving.state = ga::DragState::Moving;
  moving.reason = ga::StateReason::SteadyVelocity;
  moving.velocity.reliable = true;
  ga::SteadyEstimate est;
  est.stationarity.z = 0.5;
  auto q = [&](const ga::Classification& c, double z, ga::RunEnd end) {
    est.stationarity.z = z;
    return ga::steady_verdict(c, est, end);
  };
  EXPECT_EQ(q(moving, 0.5, ga::RunEnd::Converged).quality, "steady");
  EXPECT_TRUE(q(moving, 0.5, ga::RunEnd::Converged).steady);
  EXPECT_EQ(q(moving, 0.5, ga::RunEnd::MaxTime).quality, "max_time");
  EXPECT_FALSE(q(moving, 0.5, ga::RunEnd::MaxTime).steady);
  EXPECT_EQ(q(moving, 2.0, ga::RunEnd::Converged).quality, "decelerating");
  EXPECT_EQ(q(moving, -2.0, ga::RunEnd::MaxTime).quality, "accelerating");  // before max_time
  const ga::SteadyVerdict at_rest = q(moving, 0.5, ga::RunEnd::Stuck);
  EXPECT_EQ(at_rest.state, "stuck");
  EXPECT_EQ(at_rest.quality, "stuck");
  EXPECT_FALSE(at_rest.steady);
  ga::Classification creeping = moving;
  creeping.state = ga::DragState::Creeping;
  creeping.reason = ga::StateReason::VelocityNotResolved;
  EXPECT_EQ(q(creeping, 0.5, ga::RunEnd::MaxTime).quality, "unresolved");
  EXPECT_EQ(ga::run_end_from_string(ga::to_string(ga::RunEnd::MaxTime)), ga::RunEnd::MaxTime);
  EXPECT_EQ(ga::run_end_from_string("nonsense"), ga::RunEnd::Unknown);
}
