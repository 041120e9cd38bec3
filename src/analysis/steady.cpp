#include "analysis/steady.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granudrag::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

// ------------------------------------------------------- transient removal

Truncation mser_truncation(std::span<const double> x, std::size_t batch, double max_fraction) {
  Truncation out;
  out.method = TruncationMethod::MSER5;
  if (batch == 0) throw std::invalid_argument("mser_truncation: batch == 0");
  const std::size_t m = x.size() / batch;
  if (m < 4) return out;
  std::vector<double> z(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    double s = 0.0;
    for (std::size_t i = j * batch; i < (j + 1) * batch; ++i) s += x[i];
    z[j] = s / static_cast<double>(batch);
  }
  const auto d_max = static_cast<std::size_t>(
      std::floor(std::clamp(max_fraction, 0.0, 1.0) * static_cast<double>(m)));
  // Welford accumulation from the end: after adding z[d], (mean, m2)
  // describe z[d..m-1].
  std::vector<double> stat(m, 0.0);
  double mean = 0.0;
  double m2 = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t d = m - 1 - k;
    const double count = static_cast<double>(k + 1);
    const double delta = z[d] - mean;
    mean += delta / count;
    m2 += delta * (z[d] - mean);
    stat[d] = m2 / (count * count);
  }
  std::size_t best = 0;
  for (std::size_t d = 1; d <= std::min(d_max, m - 2); ++d) {
    if (stat[d] < stat[best]) best = d;
  }
  out.start = best * batch;
  out.criterion = stat[best];
  return out;
}

Truncation chodera_truncation(std::span<const double> x, const TruncationOptions& options) {
  Truncation out;
  out.method = TruncationMethod::Chodera;
  const std::size_t n = x.size();
  if (n < 4) return out;
  const double last = std::clamp(options.max_fraction, 0.0, 1.0) * static_cast<double>(n);
  const std::size_t candidates = std::max<std::size_t>(1, options.chodera_candidates);
  const auto stride = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(last / static_cast<double>(candidates))));
  double best_neff = -1.0;
  std::size_t best = 0;
  for (std::size_t t0 = 0; static_cast<double>(t0) <= last && t0 + 2 <= n; t0 += stride) {
    const AutocorrTime ac = integrated_autocorr_time(x.subspan(t0), options.autocorr);
    const double neff = static_cast<double>(n - t0) / (2.0 * ac.tau_int);
    if (neff > best_neff) {
      best_neff = neff;
      best = t0;
    }
  }
  out.start = best;
  out.criterion = best_neff;
  return out;
}

Truncation detect_transient(std::span<const double> x, const TruncationOptions& options) {
  if (options.method == TruncationMethod::Chodera) return chodera_truncation(x, options);
  return mser_truncation(x, options.mser_batch, options.max_fraction);
}

// ------------------------------------------------------- steady mean

SteadyEstimate estimate_steady(std::span<const double> x, const SteadyOptions& options) {
  SteadyEstimate out;
  out.truncation = detect_transient(x, options.truncation);
  out.truncation.transient_start = out.truncation.start;
  out.stationarity = geweke(x.subspan(out.truncation.start), options.stationarity);
  const auto step =
      static_cast<std::size_t>(options.stationarity_step * static_cast<double>(x.size()));
  const auto last =
      static_cast<std::size_t>(options.truncation.max_fraction * static_cast<double>(x.size()));
  while (!out.stationarity.pass && step > 0 && out.truncation.start + step <= last) {
    out.truncation.start += step;
    ++out.truncation.stationarity_steps;
    out.stationarity = geweke(x.subspan(out.truncation.start), options.stationarity);
  }
  const auto production = x.subspan(out.truncation.start);
  out.production_samples = production.size();
  out.mean = estimate_mean(production, options.mean);
  return out;
}

std::vector<double> velocity_from_positions(std::span<const double> x, double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("velocity_from_positions: dt <= 0");
  std::vector<double> v;
  if (x.size() < 2) return v;
  v.resize(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) v[i] = (x[i + 1] - x[i]) / dt;
  return v;
}

// ------------------------------------------------------- state classifier

const char* to_string(DragState state) {
  switch (state) {
    case DragState::Stuck:
      return "stuck";
    case DragState::Creeping:
      return "creeping";
    case DragState::Moving:
      return "moving";
  }
  return "unknown";
}

const char* to_string(StateReason reason) {
  switch (reason) {
    case StateReason::NetDisplacementBelowThreshold:
      return "net displacement below threshold";
    case StateReason::VelocityNotResolved:
      return "mean velocity not resolved from zero";
    case StateReason::Decelerating:
      return "non-stationary, decelerating";
    case StateReason::SteadyVelocity:
      return "steady velocity";
    case StateReason::Accelerating:
      return "non-stationary, accelerating";
  }
  return "unknown";
}

const char* to_string(RunEnd end) {
  switch (end) {
    case RunEnd::Converged:
      return "converged";
    case RunEnd::Stuck:
      return "stuck";
    case RunEnd::MaxTime:
      return "max_time";
    case RunEnd::Unknown:
      return "";
  }
  return "";
}

RunEnd run_end_from_string(const std::string& s) {
  if (s == "converged") return RunEnd::Converged;
  if (s == "stuck") return RunEnd::Stuck;
  if (s == "max_time") return RunEnd::MaxTime;
  return RunEnd::Unknown;
}

SteadyVerdict steady_verdict(const Classification& c, const SteadyEstimate& est, RunEnd end) {
  SteadyVerdict v;
  v.state = to_string(c.state);
  v.reason = to_string(c.reason);
  if (end == RunEnd::Stuck) {
    v.state = to_string(DragState::Stuck);
    v.reason = "stop rule: moved less than stuck_displacement over stuck_window";
  }
  // A pair whose speed is still rising has a velocity series dominated by
  // the trend, so the autocorrelation window does not converge; the
  // classifier calls that run moving and accelerating.
  const double z_crit = 1.96;
  if (v.state == "moving" && c.reason == StateReason::Accelerating && !c.velocity.reliable)
    v.reason = "accelerating (V still rising: its error is not reliable)";
  if (v.state == "stuck")
    v.quality = "stuck";
  else if (est.stationarity.z >= z_crit || c.reason == StateReason::Decelerating)
    v.quality = "decelerating";
  else if (est.stationarity.z <= -z_crit || c.reason == StateReason::Accelerating)
    v.quality = "accelerating";
  else if (c.reason == StateReason::VelocityNotResolved)
    v.quality = "unresolved";
  else if (end == RunEnd::MaxTime)
    v.quality = "max_time";
  else
    v.quality = "steady";
  v.steady = v.quality == "steady" && std::abs(est.stationarity.z) < z_crit;
  return v;
}

const char* to_string(StopVerdict verdict) {
  switch (verdict) {
    case StopVerdict::Continue:
      return "continue";
    case StopVerdict::Converged:
      return "converged";
    case StopVerdict::Stuck:
      return "stuck";
  }
  return "unknown";
}

Classification classify_drag(std::span<const double> x, double dt,
                             const ClassifierOptions& options) {
  if (x.size() < 2) throw std::invalid_argument("classify_drag: fewer than 2 samples");
  Classification out;
  out.displacement = x.back() - x.front();
  out.window = static_cast<double>(x.size() - 1) * dt;
  const std::vector<double> v = velocity_from_positions(x, dt);
  out.velocity = estimate_mean(v, options.mean);
  out.stationarity = geweke(v, options.stationarity);
  if (std::fabs(out.displacement) < options.stuck_displacement) {
    out.state = DragState::Stuck;
    out.reason = StateReason::NetDisplacementBelowThreshold;
  } else if (!(out.velocity.ci_lo > 0.0)) {
    out.state = DragState::Creeping;
    out.reason = StateReason::VelocityNotResolved;
  } else if (!out.velocity.reliable) {
    // A speed still rising makes the velocity series a trend, whose
    // autocorrelation window never converges: the error is unreliable even
    // at V many times its error bar. With Geweke failing upwards and the
    // interval above zero that run is moving and accelerating, not creeping.
    const bool rising = !out.stationarity.pass && out.stationarity.z < 0.0;
    out.state = rising ? DragState::Moving : DragState::Creeping;
    out.reason = rising ? StateReason::Accelerating : StateReason::VelocityNotResolved;
  } else if (!out.stationarity.pass && out.stationarity.z > 0.0) {
    out.state = DragState::Creeping;
    out.reason = StateReason::Decelerating;
  } else if (!out.stationarity.pass) {
    out.state = DragState::Moving;
    out.reason = StateReason::Accelerating;
  } else {
    out.state = DragState::Moving;
    out.reason = StateReason::SteadyVelocity;
  }
  return out;
}

// ------------------------------------------------------- online stop rule

StopDecision check_stop(std::span<const double> x, double dt, const StopOptions& options) {
  if (!(dt > 0.0)) throw std::invalid_argument("check_stop: dt <= 0");
  StopDecision out;
  out.recent_displacement = kNaN;
  if (x.size() < 2) return out;
  const std::size_t n = x.size();
  out.elapsed = static_cast<double>(n - 1) * dt;
  const auto w = static_cast<std::size_t>(std::ceil(options.stuck_window / dt - 1e-9));
  if (w >= 1 && n - 1 >= w) {
    out.recent_displacement = x[n - 1] - x[n - 1 - w];
    if (std::fabs(out.recent_displacement) < options.stuck_displacement) {
      out.verdict = StopVerdict::Stuck;
      return out;
    }
  }
  if (n - 1 < options.min_production_samples) return out;
  const std::vector<double> v = velocity_from_positions(x, dt);
  out.velocity = estimate_steady(v, options.steady);
  out.evaluated = true;
  out.relative_error = out.velocity.mean.relative_error();
  const bool enough = out.velocity.production_samples >= options.min_production_samples;
  const bool positive = out.velocity.mean.mean > 0.0;
  const bool precise = out.relative_error <= options.target_relative_error;
  const bool stationary = !options.require_stationary || out.velocity.stationarity.pass;
  if (enough && positive && out.velocity.mean.reliable && precise && stationary) {
    out.verdict = StopVerdict::Converged;
  }
  return out;
}

// ------------------------------------------------------- error against run length

std::vector<ErrorAtLength> error_against_length(std::span<const double> x, double dt,
                                                double first_length, const StopOptions& options) {
  if (!(dt > 0.0) || !(first_length > 0.0))
    throw std::invalid_argument("error_against_length: dt and first_length must be > 0");
  std::vector<ErrorAtLength> out;
  if (x.size() < 2) return out;
  const double total = static_cast<double>(x.size() - 1) * dt;
  std::vector<std::size_t> lengths;
  for (double L = first_length; L < total; L *= std::sqrt(2.0))
    lengths.push_back(static_cast<std::size_t>(std::llround(L / dt)) + 1);
  lengths.push_back(x.size());
  StopOptions opt = options;
  opt.stuck_window = 0.0;  // the reading of V, not the stuck test
  for (std::size_t n : lengths) {
    if (n < 2 ||
        (!out.empty() && n <= static_cast<std::size_t>(std::llround(out.back().length / dt)) + 1))
      continue;
    const StopDecision d = check_stop(x.first(n), dt, opt);
    ErrorAtLength e;
    e.length = d.elapsed;
    e.velocity = d.evaluated ? d.velocity.mean.mean : kNaN;
    e.relative_error = d.evaluated ? d.relative_error : kNaN;
    e.geweke_z = d.evaluated ? d.velocity.stationarity.z : kNaN;
    e.reliable = d.evaluated && d.velocity.mean.reliable;
    out.push_back(e);
  }
  return out;
}

// ------------------------------------------------------- lift

MeanEstimate mean_lift(std::span<const double> fy, IntruderSide side, const MeanOptions& options) {
  std::vector<double> lift(fy.begin(), fy.end());
  if (side == IntruderSide::Upper) {
    for (double& f : lift) f = -f;
  }
  return estimate_mean(lift, options);
}

PairLift mean_lift_pair(std::span<const double> fy_upper, std::span<const double> fy_lower,
                        const MeanOptions& options) {
  if (fy_upper.size() != fy_lower.size()) {
    throw std::invalid_argument("mean_lift_pair: series of different length");
  }
  PairLift out;
  out.upper = mean_lift(fy_upper, IntruderSide::Upper, options);
  out.lower = mean_lift(fy_lower, IntruderSide::Lower, options);
  std::vector<double> sym(fy_upper.size());
  for (std::size_t i = 0; i < sym.size(); ++i) sym[i] = 0.5 * (fy_lower[i] - fy_upper[i]);
  out.symmetric = estimate_mean(sym, options);
  return out;
}

}  // namespace granudrag::analysis
