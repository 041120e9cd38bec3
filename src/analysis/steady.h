// Steady state of a drag run: transient removal (MSER-5, Chodera's rule),
// the steady mean with its error and a stationarity check, the
// stuck / creeping / moving classifier, an online stop rule, and the mean
// lift on each intruder.
//
// Units: the functions are unit-agnostic. The defaults assume lengths in
// units of the small diameter d and times in t0 = sqrt(m / k_n); a caller
// using other units must scale the dimensional options (marked [length],
// [time]). Series are uniformly sampled; `dt` is the sampling interval.
// Positions are the unwrapped x coordinate of the intruder pair (the pair
// moves rigidly in x, pulled towards +x).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "analysis/timeseries.h"

namespace granudrag::analysis {

// ------------------------------------------------------- transient removal

enum class TruncationMethod {
  MSER5,    // White (1997), batch means of 5 (default: O(N), no tau needed)
  Chodera,  // Chodera (2016): maximise N_eff(t0) = (N - t0) / g(t0)
};

struct TruncationOptions {
  TruncationMethod method = TruncationMethod::MSER5;
  std::size_t mser_batch = 5;            // MSER batch size (5 gives MSER-5)
  double max_fraction = 0.5;             // truncation searched over the first half
  std::size_t chodera_candidates = 100;  // number of evenly spaced t0 tried
  AutocorrOptions autocorr{};            // g(t0) estimator used by Chodera's rule
};

struct Truncation {
  std::size_t start = 0;  // first sample of the production part
  TruncationMethod method = TruncationMethod::MSER5;
  double criterion = 0.0;           // MSER statistic at the optimum, or max N_eff
  std::size_t transient_start = 0;  // the method's own cut, before the stationarity steps
  int stationarity_steps = 0;       // steps of SteadyOptions::stationarity_step taken
};

// MSER-b: batch the series into means Z_j of b samples and choose
// d* = argmin_{0 <= d <= max_fraction m} sum_{j>=d} (Z_j - Zbar_d)^2 / (m-d)^2;
// start = b d*. Ties go to the smaller d. Series with fewer than 4 batches
// are not truncated.
Truncation mser_truncation(std::span<const double> x, std::size_t batch = 5,
                           double max_fraction = 0.5);

// Chodera's rule with the Sokal estimator of g = 2 tau_int on x[t0:].
Truncation chodera_truncation(std::span<const double> x, const TruncationOptions& options = {});

// Dispatches on options.method.
Truncation detect_transient(std::span<const double> x, const TruncationOptions& options = {});

// ------------------------------------------------------- steady mean

// Stationarity-guided cut (Heidelberger & Welch 1983, as R's coda does it):
// MSER-5 and Chodera's rule minimise a variance and keep a slow rise of a
// few per cent in the production part, which Geweke then rejects for the
// whole run (docs/steady-state.md, Long runs). So when Geweke fails after
// the transient cut, the cut is moved on by stationarity_step of the series
// at a time, up to truncation.max_fraction, until the rest passes; 0 turns
// it off.
struct SteadyOptions {
  TruncationOptions truncation{};
  MeanOptions mean{};
  GewekeOptions stationarity{};
  double stationarity_step = 0.1;
};

struct SteadyEstimate {
  Truncation truncation{};
  MeanEstimate mean{};          // over x[truncation.start:]
  GewekeResult stationarity{};  // over x[truncation.start:]
  std::size_t production_samples = 0;
};

// Transient removal, then the mean with error and the Geweke check on the
// production part.
SteadyEstimate estimate_steady(std::span<const double> x, const SteadyOptions& options = {});

// v_i = (x_{i+1} - x_i) / dt, i = 0..N-2: the mean velocity over each
// sampling interval. Its mean is exactly (x_{N-1} - x_0) / ((N-1) dt).
std::vector<double> velocity_from_positions(std::span<const double> x, double dt);

// ------------------------------------------------------- state classifier

enum class DragState { Stuck, Creeping, Moving };

// Why the classifier chose the state.
enum class StateReason {
  NetDisplacementBelowThreshold,  // Stuck
  VelocityNotResolved,            // Creeping: the CI of V contains 0 (or V <= 0),
                                  // or its error is unreliable with no upward trend
  Decelerating,                   // Creeping: Geweke fails with z > +z_crit
  SteadyVelocity,                 // Moving, Geweke passes
  Accelerating,                   // Moving, Geweke fails with z < -z_crit and the
                                  // CI of V is above 0 (still relaxing upwards;
                                  // the error may be unreliable under the trend)
};

const char* to_string(DragState state);
const char* to_string(StateReason reason);

struct ClassifierOptions {
  double stuck_displacement = 0.01;  // [length] net |x_end - x_start| below
                                     // this over the window => Stuck (at rest)
  MeanOptions mean{};
  GewekeOptions stationarity{};
};

struct Classification {
  DragState state = DragState::Stuck;
  StateReason reason = StateReason::NetDisplacementBelowThreshold;
  double displacement = 0.0;  // x_end - x_start [length]
  double window = 0.0;        // (N-1) dt [time]
  MeanEstimate velocity{};    // of velocity_from_positions(x, dt)
  GewekeResult stationarity{};
};

// `x` is the analysed window (after the transient), N >= 2.
Classification classify_drag(std::span<const double> x, double dt,
                             const ClassifierOptions& options = {});

// ------------------------------------------------------- online stop rule

enum class StopVerdict { Continue, Converged, Stuck };
const char* to_string(StopVerdict verdict);

struct StopOptions {
  double target_relative_error = 0.02;       // on V
  double stuck_window = 500.0;               // [time] look-back window for Stuck
  double stuck_displacement = 0.01;          // [length] (0.01 d in 500 t0: at rest)
  std::size_t min_production_samples = 200;  // velocity samples after truncation
  bool require_stationary = true;            // Converged also needs Geweke to pass
  SteadyOptions steady{};                    // applied to the velocity series
};

struct StopDecision {
  StopVerdict verdict = StopVerdict::Continue;
  double elapsed = 0.0;              // (N-1) dt
  double recent_displacement = 0.0;  // over the last stuck_window (NaN if shorter)
  bool evaluated = false;            // the steady estimate below was computed
  SteadyEstimate velocity{};         // steady estimate of V
  double relative_error = 0.0;       // velocity.mean.relative_error()
};

// Pure function of the positions so far; cost O(N tau_int). Stuck is tested
// first: the run is Stuck once it is at least stuck_window long and moved
// less than stuck_displacement over the last stuck_window. With the defaults
// (0.01 d in 500 t0) Stuck means at rest: a pair that arrests under bottom
// friction stops dead (0 displacement to the last digit), while a slow creep
// (1 d in 500 t0 and less is common just above F_Y) keeps the run going until
// it arrests, speeds up or reaches the caller's maximum. Converged: after
// MSER-5 truncation at least min_production_samples remain, V > 0, the
// estimate is reliable, se(V)/V <= target and (if required) Geweke passes.
StopDecision check_stop(std::span<const double> x, double dt, const StopOptions& options = {});

// How a drag run ended: its stop rule's verdict, or its maximum time.
enum class RunEnd { Converged, Stuck, MaxTime, Unknown };
const char* to_string(RunEnd end);  // "converged", "stuck", "max_time", ""
RunEnd run_end_from_string(const std::string& s);

// The steady stage's verdict on one run, in one place: the state (the
// classifier's, or stuck when the run's own stop rule found it at rest),
// why, and whether V is a steady speed. quality is the first condition that
// fails, in this order: stuck; decelerating (Geweke z >= 1.96 or the
// classifier's trend); accelerating (z <= -1.96 or the trend); unresolved;
// max_time; else steady. steady: quality is steady and |z| < 1.96.
struct SteadyVerdict {
  std::string state, reason, quality;
  bool steady = false;
};
SteadyVerdict steady_verdict(const Classification& c, const SteadyEstimate& estimate, RunEnd end);

// ------------------------------------------------------- error against run length

// The stop rule's reading of one prefix of a run.
struct ErrorAtLength {
  double length = 0.0;          // (n - 1) dt of the prefix [time]
  double velocity = 0.0;        // steady V of the prefix (NaN if not evaluated)
  double relative_error = 0.0;  // its se(V)/V (NaN if not evaluated)
  double geweke_z = 0.0;        // stationarity z of the prefix (NaN if not evaluated)
  bool reliable = false;        // the error estimate's window converged
};

// check_stop on the prefixes of x of run length first_length, first_length
// sqrt(2), first_length 2, ... and on the whole series: what the precision of
// V was after each length (how much a longer run bought). [time] first_length.
std::vector<ErrorAtLength> error_against_length(std::span<const double> x, double dt,
                                                double first_length,
                                                const StopOptions& options = {});

// ------------------------------------------------------- lift

// The intruders sit at y = +Delta/2 (Upper) and y = -Delta/2 (Lower).
// Lift is positive for attraction towards the other intruder:
//   lift_upper = -F_y(upper),  lift_lower = +F_y(lower).
// A single intruder has no defined lift, so there is no third value.
enum class IntruderSide { Upper, Lower };

// Mean lift with error from the production part of F_y(t) of one intruder
// (the caller passes the same window as used for V).
MeanEstimate mean_lift(std::span<const double> fy, IntruderSide side,
                       const MeanOptions& options = {});

struct PairLift {
  MeanEstimate upper{};
  MeanEstimate lower{};
  // Per-sample average (lift_upper + lift_lower) / 2: its error accounts for
  // the correlation of the two forces because it is estimated on the
  // averaged series.
  MeanEstimate symmetric{};
};

// fy_upper and fy_lower must have the same length (sampled together).
PairLift mean_lift_pair(std::span<const double> fy_upper, std::span<const double> fy_lower,
                        const MeanOptions& options = {});

}  // namespace granudrag::analysis
